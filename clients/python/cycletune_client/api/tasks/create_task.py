from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.task import Task
from ...models.task_input import TaskInput
from ...types import Response


def _get_kwargs(
    cell_id: int,
    *,
    body: TaskInput,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/cells/{cell_id}/tasks".format(
            cell_id=quote(str(cell_id), safe=""),
        ),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | Task | None:
    if response.status_code == 201:
        response_201 = Task.from_dict(response.json())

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | Task]:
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
    body: TaskInput,
) -> Response[Problem | Task]:
    """Add a cyclic task to a cell

     Validated against the cell: one position per axis, inside each axis' position range;
    dwell_s >= 0; nominal percentages in (0, 100]; at least two motions, each moving some
    axis; each motion starts where the previous one ends and the last one ends where the
    first one starts (within 1e-6 rad), since the cycle repeats.

    Args:
        cell_id (int):
        body (TaskInput): A task as sent by a client. The read-only members of a Task (`task_id`,
            `cell_id`,
            `created_at`, `updated_at`) are accepted and ignored, so that a task read with GET can be
            edited and sent back with PUT; any other unknown member is rejected.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Task]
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
    body: TaskInput,
) -> Problem | Task | None:
    """Add a cyclic task to a cell

     Validated against the cell: one position per axis, inside each axis' position range;
    dwell_s >= 0; nominal percentages in (0, 100]; at least two motions, each moving some
    axis; each motion starts where the previous one ends and the last one ends where the
    first one starts (within 1e-6 rad), since the cycle repeats.

    Args:
        cell_id (int):
        body (TaskInput): A task as sent by a client. The read-only members of a Task (`task_id`,
            `cell_id`,
            `created_at`, `updated_at`) are accepted and ignored, so that a task read with GET can be
            edited and sent back with PUT; any other unknown member is rejected.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Task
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
    body: TaskInput,
) -> Response[Problem | Task]:
    """Add a cyclic task to a cell

     Validated against the cell: one position per axis, inside each axis' position range;
    dwell_s >= 0; nominal percentages in (0, 100]; at least two motions, each moving some
    axis; each motion starts where the previous one ends and the last one ends where the
    first one starts (within 1e-6 rad), since the cycle repeats.

    Args:
        cell_id (int):
        body (TaskInput): A task as sent by a client. The read-only members of a Task (`task_id`,
            `cell_id`,
            `created_at`, `updated_at`) are accepted and ignored, so that a task read with GET can be
            edited and sent back with PUT; any other unknown member is rejected.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Task]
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
    body: TaskInput,
) -> Problem | Task | None:
    """Add a cyclic task to a cell

     Validated against the cell: one position per axis, inside each axis' position range;
    dwell_s >= 0; nominal percentages in (0, 100]; at least two motions, each moving some
    axis; each motion starts where the previous one ends and the last one ends where the
    first one starts (within 1e-6 rad), since the cycle repeats.

    Args:
        cell_id (int):
        body (TaskInput): A task as sent by a client. The read-only members of a Task (`task_id`,
            `cell_id`,
            `created_at`, `updated_at`) are accepted and ignored, so that a task read with GET can be
            edited and sent back with PUT; any other unknown member is rejected.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Task
    """

    return (
        await asyncio_detailed(
            cell_id=cell_id,
            client=client,
            body=body,
        )
    ).parsed
