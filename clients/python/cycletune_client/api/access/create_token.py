from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.created_token import CreatedToken
from ...models.problem import Problem
from ...models.token_input import TokenInput
from ...types import Response


def _get_kwargs(
    *,
    body: TokenInput,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/tokens",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> CreatedToken | Problem | None:
    if response.status_code == 201:
        response_201 = CreatedToken.from_dict(response.json())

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

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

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


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[CreatedToken | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: TokenInput,
) -> Response[CreatedToken | Problem]:
    """Create a token and show its secret, this once (admin)

     Roles: `admin` (everything, and tokens and the audit trail), `engineer` (cells, tasks,
    thermal identification, sessions), `gateway` (bound to `cell_id`: `next` and `cycles` of
    that cell's sessions, and reading that cell), `viewer` (reading). The secret is stored
    only as its SHA-256 and is not shown again. Names are unique among unrevoked tokens.

    Args:
        body (TokenInput):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[CreatedToken | Problem]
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
    body: TokenInput,
) -> CreatedToken | Problem | None:
    """Create a token and show its secret, this once (admin)

     Roles: `admin` (everything, and tokens and the audit trail), `engineer` (cells, tasks,
    thermal identification, sessions), `gateway` (bound to `cell_id`: `next` and `cycles` of
    that cell's sessions, and reading that cell), `viewer` (reading). The secret is stored
    only as its SHA-256 and is not shown again. Names are unique among unrevoked tokens.

    Args:
        body (TokenInput):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        CreatedToken | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: TokenInput,
) -> Response[CreatedToken | Problem]:
    """Create a token and show its secret, this once (admin)

     Roles: `admin` (everything, and tokens and the audit trail), `engineer` (cells, tasks,
    thermal identification, sessions), `gateway` (bound to `cell_id`: `next` and `cycles` of
    that cell's sessions, and reading that cell), `viewer` (reading). The secret is stored
    only as its SHA-256 and is not shown again. Names are unique among unrevoked tokens.

    Args:
        body (TokenInput):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[CreatedToken | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: TokenInput,
) -> CreatedToken | Problem | None:
    """Create a token and show its secret, this once (admin)

     Roles: `admin` (everything, and tokens and the audit trail), `engineer` (cells, tasks,
    thermal identification, sessions), `gateway` (bound to `cell_id`: `next` and `cycles` of
    that cell's sessions, and reading that cell), `viewer` (reading). The secret is stored
    only as its SHA-256 and is not shown again. Names are unique among unrevoked tokens.

    Args:
        body (TokenInput):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        CreatedToken | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
