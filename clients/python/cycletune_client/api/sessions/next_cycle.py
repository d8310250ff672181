from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.cycle_request import CycleRequest
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    session_id: int,
    *,
    wait_s: float | Unset = UNSET,
    sample_period_s: float | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["wait_s"] = wait_s

    params["sample_period_s"] = sample_period_s

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/sessions/{session_id}/next".format(
            session_id=quote(str(session_id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Any | CycleRequest | Problem | None:
    if response.status_code == 200:
        response_200 = CycleRequest.from_dict(response.json())

        return response_200

    if response.status_code == 204:
        response_204 = cast(Any, None)
        return response_204

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())

        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())

        return response_403

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())

        return response_404

    if response.status_code == 409:
        response_409 = Problem.from_dict(response.json())

        return response_409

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
) -> Response[Any | CycleRequest | Problem]:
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
    wait_s: float | Unset = UNSET,
    sample_period_s: float | Unset = UNSET,
) -> Response[Any | CycleRequest | Problem]:
    """The cycle the cell must run next

     The PLC gateway's loop: get the next cycle, run it, post its measurement to `cycles`.
    The same cycle is answered until its measurement is accepted; a restarted service
    answers the very same cycle. 204 once the session has ended. While the session is
    paused the answer is a 409, after waiting up to `wait_s` for it to be resumed.

    Args:
        session_id (int):
        wait_s (float | Unset):
        sample_period_s (float | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | CycleRequest | Problem]
    """

    kwargs = _get_kwargs(
        session_id=session_id,
        wait_s=wait_s,
        sample_period_s=sample_period_s,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
    wait_s: float | Unset = UNSET,
    sample_period_s: float | Unset = UNSET,
) -> Any | CycleRequest | Problem | None:
    """The cycle the cell must run next

     The PLC gateway's loop: get the next cycle, run it, post its measurement to `cycles`.
    The same cycle is answered until its measurement is accepted; a restarted service
    answers the very same cycle. 204 once the session has ended. While the session is
    paused the answer is a 409, after waiting up to `wait_s` for it to be resumed.

    Args:
        session_id (int):
        wait_s (float | Unset):
        sample_period_s (float | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | CycleRequest | Problem
    """

    return sync_detailed(
        session_id=session_id,
        client=client,
        wait_s=wait_s,
        sample_period_s=sample_period_s,
    ).parsed


async def asyncio_detailed(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
    wait_s: float | Unset = UNSET,
    sample_period_s: float | Unset = UNSET,
) -> Response[Any | CycleRequest | Problem]:
    """The cycle the cell must run next

     The PLC gateway's loop: get the next cycle, run it, post its measurement to `cycles`.
    The same cycle is answered until its measurement is accepted; a restarted service
    answers the very same cycle. 204 once the session has ended. While the session is
    paused the answer is a 409, after waiting up to `wait_s` for it to be resumed.

    Args:
        session_id (int):
        wait_s (float | Unset):
        sample_period_s (float | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Any | CycleRequest | Problem]
    """

    kwargs = _get_kwargs(
        session_id=session_id,
        wait_s=wait_s,
        sample_period_s=sample_period_s,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
    wait_s: float | Unset = UNSET,
    sample_period_s: float | Unset = UNSET,
) -> Any | CycleRequest | Problem | None:
    """The cycle the cell must run next

     The PLC gateway's loop: get the next cycle, run it, post its measurement to `cycles`.
    The same cycle is answered until its measurement is accepted; a restarted service
    answers the very same cycle. 204 once the session has ended. While the session is
    paused the answer is a 409, after waiting up to `wait_s` for it to be resumed.

    Args:
        session_id (int):
        wait_s (float | Unset):
        sample_period_s (float | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Any | CycleRequest | Problem
    """

    return (
        await asyncio_detailed(
            session_id=session_id,
            client=client,
            wait_s=wait_s,
            sample_period_s=sample_period_s,
        )
    ).parsed
