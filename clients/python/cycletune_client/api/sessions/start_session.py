from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.session import Session
from ...models.session_start import SessionStart
from ...types import Response


def _get_kwargs(
    cell_id: int,
    *,
    body: SessionStart,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/cells/{cell_id}/sessions".format(
            cell_id=quote(str(cell_id), safe=""),
        ),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | Session | None:
    if response.status_code == 201:
        response_201 = Session.from_dict(response.json())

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

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | Session]:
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
    body: SessionStart,
) -> Response[Problem | Session]:
    """Start an optimization session for a task of the cell

     Freezes the cell and the task as they are now (later edits do not reach the session)
    and proposes the nominal cycle first. The parameters are the acceleration, velocity and
    deceleration of each motion as multiples of their nominal values (`bang_zero_bang`), or
    the thermal budget of each motion (`spline`, the complete two-level algorithm). Omitted
    settings take their defaults, shown in the answer's `spec`. A cell runs one active
    (running or paused) session at a time: a second start is a 409 naming the first.

    Args:
        cell_id (int):
        body (SessionStart): The task to optimize and the session's settings; every setting but
            `generator` has a
            default. Unknown members are rejected; a setting that is null takes its default.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Session]
    """

    kwargs = _get_kwargs(
        cell_id=cell_id,
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
    body: SessionStart,
) -> Problem | Session | None:
    """Start an optimization session for a task of the cell

     Freezes the cell and the task as they are now (later edits do not reach the session)
    and proposes the nominal cycle first. The parameters are the acceleration, velocity and
    deceleration of each motion as multiples of their nominal values (`bang_zero_bang`), or
    the thermal budget of each motion (`spline`, the complete two-level algorithm). Omitted
    settings take their defaults, shown in the answer's `spec`. A cell runs one active
    (running or paused) session at a time: a second start is a 409 naming the first.

    Args:
        cell_id (int):
        body (SessionStart): The task to optimize and the session's settings; every setting but
            `generator` has a
            default. Unknown members are rejected; a setting that is null takes its default.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Session
    """

    return sync_detailed(
        cell_id=cell_id,
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
    body: SessionStart,
) -> Response[Problem | Session]:
    """Start an optimization session for a task of the cell

     Freezes the cell and the task as they are now (later edits do not reach the session)
    and proposes the nominal cycle first. The parameters are the acceleration, velocity and
    deceleration of each motion as multiples of their nominal values (`bang_zero_bang`), or
    the thermal budget of each motion (`spline`, the complete two-level algorithm). Omitted
    settings take their defaults, shown in the answer's `spec`. A cell runs one active
    (running or paused) session at a time: a second start is a 409 naming the first.

    Args:
        cell_id (int):
        body (SessionStart): The task to optimize and the session's settings; every setting but
            `generator` has a
            default. Unknown members are rejected; a setting that is null takes its default.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Session]
    """

    kwargs = _get_kwargs(
        cell_id=cell_id,
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
    body: SessionStart,
) -> Problem | Session | None:
    """Start an optimization session for a task of the cell

     Freezes the cell and the task as they are now (later edits do not reach the session)
    and proposes the nominal cycle first. The parameters are the acceleration, velocity and
    deceleration of each motion as multiples of their nominal values (`bang_zero_bang`), or
    the thermal budget of each motion (`spline`, the complete two-level algorithm). Omitted
    settings take their defaults, shown in the answer's `spec`. A cell runs one active
    (running or paused) session at a time: a second start is a 409 naming the first.

    Args:
        cell_id (int):
        body (SessionStart): The task to optimize and the session's settings; every setting but
            `generator` has a
            default. Unknown members are rejected; a setting that is null takes its default.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Session
    """

    return (
        await asyncio_detailed(
            cell_id=cell_id,
            client=client,
            body=body,
        )
    ).parsed
