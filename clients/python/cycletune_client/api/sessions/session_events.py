from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    session_id: int,
) -> dict[str, Any]:

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/sessions/{session_id}/events".format(
            session_id=quote(str(session_id), safe=""),
        ),
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | None:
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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
) -> Response[Problem]:
    """Follow a session as server-sent events

     A `text/event-stream` that opens with the session as `GET /v1/sessions/{session_id}`
    returns it, and sends it again after every change: each accepted measurement, each
    pause, resume or cancel. Events are named `session`; their `id` is
    `{cycles_used}:{state}`; their `data` is the Session as JSON. Changes in quick succession
    may come as one event with the latest state. The stream ends after the event of an ended
    session (converged, stopped, failed or cancelled); an ended session sends that one event.
    A comment is sent every 15 s while nothing happens, and a shutdown of the service ends
    every stream (clients reconnect). Dashboards refresh on each event instead of polling.

    Args:
        session_id (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem]
    """

    kwargs = _get_kwargs(
        session_id=session_id,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
) -> Problem | None:
    """Follow a session as server-sent events

     A `text/event-stream` that opens with the session as `GET /v1/sessions/{session_id}`
    returns it, and sends it again after every change: each accepted measurement, each
    pause, resume or cancel. Events are named `session`; their `id` is
    `{cycles_used}:{state}`; their `data` is the Session as JSON. Changes in quick succession
    may come as one event with the latest state. The stream ends after the event of an ended
    session (converged, stopped, failed or cancelled); an ended session sends that one event.
    A comment is sent every 15 s while nothing happens, and a shutdown of the service ends
    every stream (clients reconnect). Dashboards refresh on each event instead of polling.

    Args:
        session_id (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem
    """

    return sync_detailed(
        session_id=session_id,
        client=client,
    ).parsed


async def asyncio_detailed(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
) -> Response[Problem]:
    """Follow a session as server-sent events

     A `text/event-stream` that opens with the session as `GET /v1/sessions/{session_id}`
    returns it, and sends it again after every change: each accepted measurement, each
    pause, resume or cancel. Events are named `session`; their `id` is
    `{cycles_used}:{state}`; their `data` is the Session as JSON. Changes in quick succession
    may come as one event with the latest state. The stream ends after the event of an ended
    session (converged, stopped, failed or cancelled); an ended session sends that one event.
    A comment is sent every 15 s while nothing happens, and a shutdown of the service ends
    every stream (clients reconnect). Dashboards refresh on each event instead of polling.

    Args:
        session_id (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem]
    """

    kwargs = _get_kwargs(
        session_id=session_id,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
) -> Problem | None:
    """Follow a session as server-sent events

     A `text/event-stream` that opens with the session as `GET /v1/sessions/{session_id}`
    returns it, and sends it again after every change: each accepted measurement, each
    pause, resume or cancel. Events are named `session`; their `id` is
    `{cycles_used}:{state}`; their `data` is the Session as JSON. Changes in quick succession
    may come as one event with the latest state. The stream ends after the event of an ended
    session (converged, stopped, failed or cancelled); an ended session sends that one event.
    A comment is sent every 15 s while nothing happens, and a shutdown of the service ends
    every stream (clients reconnect). Dashboards refresh on each event instead of polling.

    Args:
        session_id (int):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem
    """

    return (
        await asyncio_detailed(
            session_id=session_id,
            client=client,
        )
    ).parsed
