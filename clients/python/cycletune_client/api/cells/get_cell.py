from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.cell import Cell
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    cell_id: int,
) -> dict[str, Any]:

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/cells/{cell_id}".format(
            cell_id=quote(str(cell_id), safe=""),
        ),
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Cell | Problem | None:
    if response.status_code == 200:
        response_200 = Cell.from_dict(response.json())

        return response_200

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())

        return response_403

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())

        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Cell | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
) -> Response[Cell | Problem]:
    """One cell

    Args:
        cell_id (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Cell | Problem]
    """

    kwargs = _get_kwargs(
        cell_id=cell_id,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
) -> Cell | Problem | None:
    """One cell

    Args:
        cell_id (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Cell | Problem
    """

    return sync_detailed(
        cell_id=cell_id,
        client=client,
    ).parsed


async def asyncio_detailed(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
) -> Response[Cell | Problem]:
    """One cell

    Args:
        cell_id (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Cell | Problem]
    """

    kwargs = _get_kwargs(
        cell_id=cell_id,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
) -> Cell | Problem | None:
    """One cell

    Args:
        cell_id (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Cell | Problem
    """

    return (
        await asyncio_detailed(
            cell_id=cell_id,
            client=client,
        )
    ).parsed
