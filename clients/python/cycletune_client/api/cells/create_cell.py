from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.cell import Cell
from ...models.cell_input import CellInput
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    *,
    body: CellInput,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/cells",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Cell | Problem | None:
    if response.status_code == 201:
        response_201 = Cell.from_dict(response.json())

        return response_201

    if response.status_code == 400:
        response_400 = Problem.from_dict(response.json())

        return response_400

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())

        return response_403

    if response.status_code == 408:
        response_408 = Problem.from_dict(response.json())

        return response_408

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())

        return response_413

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())

        return response_415

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if response.status_code == 429:
        response_429 = Problem.from_dict(response.json())

        return response_429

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
    *,
    client: AuthenticatedClient | Client,
    body: CellInput,
) -> Response[Cell | Problem]:
    """Register a robot cell

     Validates every field: finite numbers of magnitude at most 1e9, inertias and limits > 0,
    friction >= 0, position_max > position_min, thermal matrices of shape points × axes,
    and a thermal budget at every point (T_max > T_amb + gamma).

    Args:
        body (CellInput): A cell as sent by a client. The read-only members of a Cell (`cell_id`,
            `created_at`,
            `updated_at`) are accepted and ignored, so that a cell read with GET can be edited and
            sent back with PUT; any other unknown member is rejected.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Cell | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    body: CellInput,
) -> Cell | Problem | None:
    """Register a robot cell

     Validates every field: finite numbers of magnitude at most 1e9, inertias and limits > 0,
    friction >= 0, position_max > position_min, thermal matrices of shape points × axes,
    and a thermal budget at every point (T_max > T_amb + gamma).

    Args:
        body (CellInput): A cell as sent by a client. The read-only members of a Cell (`cell_id`,
            `created_at`,
            `updated_at`) are accepted and ignored, so that a cell read with GET can be edited and
            sent back with PUT; any other unknown member is rejected.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Cell | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: CellInput,
) -> Response[Cell | Problem]:
    """Register a robot cell

     Validates every field: finite numbers of magnitude at most 1e9, inertias and limits > 0,
    friction >= 0, position_max > position_min, thermal matrices of shape points × axes,
    and a thermal budget at every point (T_max > T_amb + gamma).

    Args:
        body (CellInput): A cell as sent by a client. The read-only members of a Cell (`cell_id`,
            `created_at`,
            `updated_at`) are accepted and ignored, so that a cell read with GET can be edited and
            sent back with PUT; any other unknown member is rejected.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Cell | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: CellInput,
) -> Cell | Problem | None:
    """Register a robot cell

     Validates every field: finite numbers of magnitude at most 1e9, inertias and limits > 0,
    friction >= 0, position_max > position_min, thermal matrices of shape points × axes,
    and a thermal budget at every point (T_max > T_amb + gamma).

    Args:
        body (CellInput): A cell as sent by a client. The read-only members of a Cell (`cell_id`,
            `created_at`,
            `updated_at`) are accepted and ignored, so that a cell read with GET can be edited and
            sent back with PUT; any other unknown member is rejected.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Cell | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
