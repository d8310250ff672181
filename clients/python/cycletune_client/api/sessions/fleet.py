from http import HTTPStatus
from typing import Any, cast

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.fleet import Fleet
from ...models.fleet_sort import FleetSort
from ...models.problem import Problem
from ...models.session_state import SessionState
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    after: str | Unset = UNSET,
    limit: int | Unset = 100,
    sort: FleetSort | Unset = UNSET,
    cell: int | Unset = UNSET,
    state: SessionState | Unset = UNSET,
    q: str | Unset = UNSET,
    if_none_match: str | Unset = UNSET,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}
    if not isinstance(if_none_match, Unset):
        headers["If-None-Match"] = if_none_match

    params: dict[str, Any] = {}

    params["after"] = after

    params["limit"] = limit

    json_sort: str | Unset = UNSET
    if not isinstance(sort, Unset):
        json_sort = sort.value

    params["sort"] = json_sort

    params["cell"] = cell

    json_state: str | Unset = UNSET
    if not isinstance(state, Unset):
        json_state = state.value

    params["state"] = json_state

    params["q"] = q

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/fleet",
        "params": params,
    }

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Any | Fleet | Problem | None:
    if response.status_code == 200:
        response_200 = Fleet.from_dict(response.json())

        return response_200

    if response.status_code == 304:
        response_304 = cast(Any, None)
        return response_304

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())

        return response_403

    if response.status_code == 422:
        response_422 = Problem.from_dict(response.json())

        return response_422

    if response.status_code == 503:
        response_503 = Problem.from_dict(response.json())

        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[Any | Fleet | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    after: str | Unset = UNSET,
    limit: int | Unset = 100,
    sort: FleetSort | Unset = UNSET,
    cell: int | Unset = UNSET,
    state: SessionState | Unset = UNSET,
    q: str | Unset = UNSET,
    if_none_match: str | Unset = UNSET,
) -> Response[Any | Fleet | Problem]:
    """The cells with their latest session, a page at a time, for fleet dashboards

     One row per cell: its key, its name and its latest session as
    `GET /v1/sessions/{session_id}` returns it (the active one when the cell has one), or
    null before its first session. Filtered by the state of the latest session, by cell
    and by name; in key order, or sorted across the whole filtered fleet by `sort` before
    paging (ties by cell key); a page at a time (`after` is the `next_after` of the page
    before). Every page carries `summary`, the alert counts of every cell that passes the
    filters, not only of the page. The answer carries an `ETag`; sent back in
    `If-None-Match`, it is answered 304 without a body while the page is unchanged, so
    that polling an unchanged fleet moves no data.

    Args:
        after (str | Unset):
        limit (int | Unset):  Default: 100.
        sort (FleetSort | Unset):
        cell (int | Unset):
        state (SessionState | Unset): running: waiting for the pending cycle's measurement;
            paused: held by an operator;
            converged, stopped (stop rule), failed (no feasible start, aborted cycles): ended by the
            optimizer; cancelled: ended by an operator.
        q (str | Unset):
        if_none_match (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | Fleet | Problem]
    """

    kwargs = _get_kwargs(
        after=after,
        limit=limit,
        sort=sort,
        cell=cell,
        state=state,
        q=q,
        if_none_match=if_none_match,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    after: str | Unset = UNSET,
    limit: int | Unset = 100,
    sort: FleetSort | Unset = UNSET,
    cell: int | Unset = UNSET,
    state: SessionState | Unset = UNSET,
    q: str | Unset = UNSET,
    if_none_match: str | Unset = UNSET,
) -> Any | Fleet | Problem | None:
    """The cells with their latest session, a page at a time, for fleet dashboards

     One row per cell: its key, its name and its latest session as
    `GET /v1/sessions/{session_id}` returns it (the active one when the cell has one), or
    null before its first session. Filtered by the state of the latest session, by cell
    and by name; in key order, or sorted across the whole filtered fleet by `sort` before
    paging (ties by cell key); a page at a time (`after` is the `next_after` of the page
    before). Every page carries `summary`, the alert counts of every cell that passes the
    filters, not only of the page. The answer carries an `ETag`; sent back in
    `If-None-Match`, it is answered 304 without a body while the page is unchanged, so
    that polling an unchanged fleet moves no data.

    Args:
        after (str | Unset):
        limit (int | Unset):  Default: 100.
        sort (FleetSort | Unset):
        cell (int | Unset):
        state (SessionState | Unset): running: waiting for the pending cycle's measurement;
            paused: held by an operator;
            converged, stopped (stop rule), failed (no feasible start, aborted cycles): ended by the
            optimizer; cancelled: ended by an operator.
        q (str | Unset):
        if_none_match (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | Fleet | Problem
    """

    return sync_detailed(
        client=client,
        after=after,
        limit=limit,
        sort=sort,
        cell=cell,
        state=state,
        q=q,
        if_none_match=if_none_match,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    after: str | Unset = UNSET,
    limit: int | Unset = 100,
    sort: FleetSort | Unset = UNSET,
    cell: int | Unset = UNSET,
    state: SessionState | Unset = UNSET,
    q: str | Unset = UNSET,
    if_none_match: str | Unset = UNSET,
) -> Response[Any | Fleet | Problem]:
    """The cells with their latest session, a page at a time, for fleet dashboards

     One row per cell: its key, its name and its latest session as
    `GET /v1/sessions/{session_id}` returns it (the active one when the cell has one), or
    null before its first session. Filtered by the state of the latest session, by cell
    and by name; in key order, or sorted across the whole filtered fleet by `sort` before
    paging (ties by cell key); a page at a time (`after` is the `next_after` of the page
    before). Every page carries `summary`, the alert counts of every cell that passes the
    filters, not only of the page. The answer carries an `ETag`; sent back in
    `If-None-Match`, it is answered 304 without a body while the page is unchanged, so
    that polling an unchanged fleet moves no data.

    Args:
        after (str | Unset):
        limit (int | Unset):  Default: 100.
        sort (FleetSort | Unset):
        cell (int | Unset):
        state (SessionState | Unset): running: waiting for the pending cycle's measurement;
            paused: held by an operator;
            converged, stopped (stop rule), failed (no feasible start, aborted cycles): ended by the
            optimizer; cancelled: ended by an operator.
        q (str | Unset):
        if_none_match (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | Fleet | Problem]
    """

    kwargs = _get_kwargs(
        after=after,
        limit=limit,
        sort=sort,
        cell=cell,
        state=state,
        q=q,
        if_none_match=if_none_match,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    after: str | Unset = UNSET,
    limit: int | Unset = 100,
    sort: FleetSort | Unset = UNSET,
    cell: int | Unset = UNSET,
    state: SessionState | Unset = UNSET,
    q: str | Unset = UNSET,
    if_none_match: str | Unset = UNSET,
) -> Any | Fleet | Problem | None:
    """The cells with their latest session, a page at a time, for fleet dashboards

     One row per cell: its key, its name and its latest session as
    `GET /v1/sessions/{session_id}` returns it (the active one when the cell has one), or
    null before its first session. Filtered by the state of the latest session, by cell
    and by name; in key order, or sorted across the whole filtered fleet by `sort` before
    paging (ties by cell key); a page at a time (`after` is the `next_after` of the page
    before). Every page carries `summary`, the alert counts of every cell that passes the
    filters, not only of the page. The answer carries an `ETag`; sent back in
    `If-None-Match`, it is answered 304 without a body while the page is unchanged, so
    that polling an unchanged fleet moves no data.

    Args:
        after (str | Unset):
        limit (int | Unset):  Default: 100.
        sort (FleetSort | Unset):
        cell (int | Unset):
        state (SessionState | Unset): running: waiting for the pending cycle's measurement;
            paused: held by an operator;
            converged, stopped (stop rule), failed (no feasible start, aborted cycles): ended by the
            optimizer; cancelled: ended by an operator.
        q (str | Unset):
        if_none_match (str | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | Fleet | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            after=after,
            limit=limit,
            sort=sort,
            cell=cell,
            state=state,
            q=q,
            if_none_match=if_none_match,
        )
    ).parsed
