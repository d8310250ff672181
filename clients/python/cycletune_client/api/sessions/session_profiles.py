from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.session_profiles import SessionProfiles
from ...types import UNSET, Response, Unset


def _get_kwargs(
    session_id: int,
    *,
    samples: int | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["samples"] = samples

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/sessions/{session_id}/profiles".format(
            session_id=quote(str(session_id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Problem | SessionProfiles | None:
    if response.status_code == 200:
        response_200 = SessionProfiles.from_dict(response.json())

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
) -> Response[Problem | SessionProfiles]:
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
    samples: int | Unset = UNSET,
) -> Response[Problem | SessionProfiles]:
    """Joint velocity and torque profiles of the current and the best cycle

     Samples every motion of the pending cycle (`current`, null once the session has ended)
    and of the best cycle measured within the temperature limits (`best`, null before any)
    through the cell frozen at the session's start: joint velocities q̇ = Q'·λ̇ and torques Γ
    of eq. (37) of the report (inertia, Coriolis and centrifugal, friction, gravity), against
    time from the start of each motion. `samples` instants are spread evenly over each motion,
    plus both sides of every breakpoint of its time law, so torque steps plot as steps; the
    first and last samples are the robot at rest. The joint limits come along for drawing.

    Args:
        session_id (int):
        samples (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | SessionProfiles]
    """

    kwargs = _get_kwargs(
        session_id=session_id,
        samples=samples,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
    samples: int | Unset = UNSET,
) -> Problem | SessionProfiles | None:
    """Joint velocity and torque profiles of the current and the best cycle

     Samples every motion of the pending cycle (`current`, null once the session has ended)
    and of the best cycle measured within the temperature limits (`best`, null before any)
    through the cell frozen at the session's start: joint velocities q̇ = Q'·λ̇ and torques Γ
    of eq. (37) of the report (inertia, Coriolis and centrifugal, friction, gravity), against
    time from the start of each motion. `samples` instants are spread evenly over each motion,
    plus both sides of every breakpoint of its time law, so torque steps plot as steps; the
    first and last samples are the robot at rest. The joint limits come along for drawing.

    Args:
        session_id (int):
        samples (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | SessionProfiles
    """

    return sync_detailed(
        session_id=session_id,
        client=client,
        samples=samples,
    ).parsed


async def asyncio_detailed(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
    samples: int | Unset = UNSET,
) -> Response[Problem | SessionProfiles]:
    """Joint velocity and torque profiles of the current and the best cycle

     Samples every motion of the pending cycle (`current`, null once the session has ended)
    and of the best cycle measured within the temperature limits (`best`, null before any)
    through the cell frozen at the session's start: joint velocities q̇ = Q'·λ̇ and torques Γ
    of eq. (37) of the report (inertia, Coriolis and centrifugal, friction, gravity), against
    time from the start of each motion. `samples` instants are spread evenly over each motion,
    plus both sides of every breakpoint of its time law, so torque steps plot as steps; the
    first and last samples are the robot at rest. The joint limits come along for drawing.

    Args:
        session_id (int):
        samples (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | SessionProfiles]
    """

    kwargs = _get_kwargs(
        session_id=session_id,
        samples=samples,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
    samples: int | Unset = UNSET,
) -> Problem | SessionProfiles | None:
    """Joint velocity and torque profiles of the current and the best cycle

     Samples every motion of the pending cycle (`current`, null once the session has ended)
    and of the best cycle measured within the temperature limits (`best`, null before any)
    through the cell frozen at the session's start: joint velocities q̇ = Q'·λ̇ and torques Γ
    of eq. (37) of the report (inertia, Coriolis and centrifugal, friction, gravity), against
    time from the start of each motion. `samples` instants are spread evenly over each motion,
    plus both sides of every breakpoint of its time law, so torque steps plot as steps; the
    first and last samples are the robot at rest. The joint limits come along for drawing.

    Args:
        session_id (int):
        samples (int | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | SessionProfiles
    """

    return (
        await asyncio_detailed(
            session_id=session_id,
            client=client,
            samples=samples,
        )
    ).parsed
