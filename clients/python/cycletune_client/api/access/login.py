from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.login_input import LoginInput
from ...models.me import Me
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    *,
    body: LoginInput,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/login",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Me | Problem | None:
    if response.status_code == 200:
        response_200 = Me.from_dict(response.json())

        return response_200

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

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Me | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: LoginInput,
) -> Response[Me | Problem]:
    """Keep a token in the dashboard's cookie

     Checks the token and answers with `Set-Cookie: cycletune_token=…; Path=/; HttpOnly;
    SameSite=Strict` (and `Secure` behind a TLS proxy that sends `X-Forwarded-Proto:
    https`). Gateway tokens do not log in (403). Writes authenticated by the cookie need an
    `Origin` header of this service.

    Args:
        body (LoginInput):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Me | Problem]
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
    body: LoginInput,
) -> Me | Problem | None:
    """Keep a token in the dashboard's cookie

     Checks the token and answers with `Set-Cookie: cycletune_token=…; Path=/; HttpOnly;
    SameSite=Strict` (and `Secure` behind a TLS proxy that sends `X-Forwarded-Proto:
    https`). Gateway tokens do not log in (403). Writes authenticated by the cookie need an
    `Origin` header of this service.

    Args:
        body (LoginInput):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Me | Problem
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: LoginInput,
) -> Response[Me | Problem]:
    """Keep a token in the dashboard's cookie

     Checks the token and answers with `Set-Cookie: cycletune_token=…; Path=/; HttpOnly;
    SameSite=Strict` (and `Secure` behind a TLS proxy that sends `X-Forwarded-Proto:
    https`). Gateway tokens do not log in (403). Writes authenticated by the cookie need an
    `Origin` header of this service.

    Args:
        body (LoginInput):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Me | Problem]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: LoginInput,
) -> Me | Problem | None:
    """Keep a token in the dashboard's cookie

     Checks the token and answers with `Set-Cookie: cycletune_token=…; Path=/; HttpOnly;
    SameSite=Strict` (and `Secure` behind a TLS proxy that sends `X-Forwarded-Proto:
    https`). Gateway tokens do not log in (403). Writes authenticated by the cookie need an
    `Origin` header of this service.

    Args:
        body (LoginInput):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Me | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
