import datetime
from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.audit_list import AuditList
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    actor: str | Unset = UNSET,
    method: str | Unset = UNSET,
    path: str | Unset = UNSET,
    since: datetime.datetime | Unset = UNSET,
    until: datetime.datetime | Unset = UNSET,
    before: int | Unset = UNSET,
    limit: int | Unset = 100,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["actor"] = actor

    params["method"] = method

    params["path"] = path

    json_since: str | Unset = UNSET
    if not isinstance(since, Unset):
        json_since = since.isoformat()
    params["since"] = json_since

    json_until: str | Unset = UNSET
    if not isinstance(until, Unset):
        json_until = until.isoformat()
    params["until"] = json_until

    params["before"] = before

    params["limit"] = limit

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/audit",
        "params": params,
    }

    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> AuditList | Problem | None:
    if response.status_code == 200:
        response_200 = AuditList.from_dict(response.json())

        return response_200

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[AuditList | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    actor: str | Unset = UNSET,
    method: str | Unset = UNSET,
    path: str | Unset = UNSET,
    since: datetime.datetime | Unset = UNSET,
    until: datetime.datetime | Unset = UNSET,
    before: int | Unset = UNSET,
    limit: int | Unset = 100,
) -> Response[AuditList | Problem]:
    """The audit trail of writes, newest first (admin)

     One event per successful change (cells, tasks, applied identifications, session starts,
    pauses, resumes and cancels, tokens), naming the token that made it. Measurements are
    not repeated here: the session's history names the gateway of each
    (`GET /v1/sessions/{session_id}/history`, `measurements`).

    Args:
        actor (str | Unset):
        method (str | Unset):
        path (str | Unset):
        since (datetime.datetime | Unset):
        until (datetime.datetime | Unset):
        before (int | Unset):
        limit (int | Unset):  Default: 100.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[AuditList | Problem]
    """

    kwargs = _get_kwargs(
        actor=actor,
        method=method,
        path=path,
        since=since,
        until=until,
        before=before,
        limit=limit,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    actor: str | Unset = UNSET,
    method: str | Unset = UNSET,
    path: str | Unset = UNSET,
    since: datetime.datetime | Unset = UNSET,
    until: datetime.datetime | Unset = UNSET,
    before: int | Unset = UNSET,
    limit: int | Unset = 100,
) -> AuditList | Problem | None:
    """The audit trail of writes, newest first (admin)

     One event per successful change (cells, tasks, applied identifications, session starts,
    pauses, resumes and cancels, tokens), naming the token that made it. Measurements are
    not repeated here: the session's history names the gateway of each
    (`GET /v1/sessions/{session_id}/history`, `measurements`).

    Args:
        actor (str | Unset):
        method (str | Unset):
        path (str | Unset):
        since (datetime.datetime | Unset):
        until (datetime.datetime | Unset):
        before (int | Unset):
        limit (int | Unset):  Default: 100.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        AuditList | Problem
    """

    return sync_detailed(
        client=client,
        actor=actor,
        method=method,
        path=path,
        since=since,
        until=until,
        before=before,
        limit=limit,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    actor: str | Unset = UNSET,
    method: str | Unset = UNSET,
    path: str | Unset = UNSET,
    since: datetime.datetime | Unset = UNSET,
    until: datetime.datetime | Unset = UNSET,
    before: int | Unset = UNSET,
    limit: int | Unset = 100,
) -> Response[AuditList | Problem]:
    """The audit trail of writes, newest first (admin)

     One event per successful change (cells, tasks, applied identifications, session starts,
    pauses, resumes and cancels, tokens), naming the token that made it. Measurements are
    not repeated here: the session's history names the gateway of each
    (`GET /v1/sessions/{session_id}/history`, `measurements`).

    Args:
        actor (str | Unset):
        method (str | Unset):
        path (str | Unset):
        since (datetime.datetime | Unset):
        until (datetime.datetime | Unset):
        before (int | Unset):
        limit (int | Unset):  Default: 100.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[AuditList | Problem]
    """

    kwargs = _get_kwargs(
        actor=actor,
        method=method,
        path=path,
        since=since,
        until=until,
        before=before,
        limit=limit,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    actor: str | Unset = UNSET,
    method: str | Unset = UNSET,
    path: str | Unset = UNSET,
    since: datetime.datetime | Unset = UNSET,
    until: datetime.datetime | Unset = UNSET,
    before: int | Unset = UNSET,
    limit: int | Unset = 100,
) -> AuditList | Problem | None:
    """The audit trail of writes, newest first (admin)

     One event per successful change (cells, tasks, applied identifications, session starts,
    pauses, resumes and cancels, tokens), naming the token that made it. Measurements are
    not repeated here: the session's history names the gateway of each
    (`GET /v1/sessions/{session_id}/history`, `measurements`).

    Args:
        actor (str | Unset):
        method (str | Unset):
        path (str | Unset):
        since (datetime.datetime | Unset):
        until (datetime.datetime | Unset):
        before (int | Unset):
        limit (int | Unset):  Default: 100.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        AuditList | Problem
    """

    return (
        await asyncio_detailed(
            client=client,
            actor=actor,
            method=method,
            path=path,
            since=since,
            until=until,
            before=before,
            limit=limit,
        )
    ).parsed
