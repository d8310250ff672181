from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.aborted_measurement import AbortedMeasurement
from ...models.completed_measurement import CompletedMeasurement
from ...models.measurement_outcome import MeasurementOutcome
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    session_id: int,
    *,
    body: AbortedMeasurement | CompletedMeasurement,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/sessions/{session_id}/cycles".format(
            session_id=quote(str(session_id), safe=""),
        ),
    }

    if isinstance(body, CompletedMeasurement):
        _kwargs["json"] = body.to_dict()
    else:
        _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> MeasurementOutcome | Problem | None:
    if response.status_code == 200:
        response_200 = MeasurementOutcome.from_dict(response.json())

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


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[MeasurementOutcome | Problem]:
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
    body: AbortedMeasurement | CompletedMeasurement,
) -> Response[MeasurementOutcome | Problem]:
    """The measurement of the pending cycle

     What the cell measured while running the pending cycle: its cycle time and either raw
    traces (timestamps, torque and velocity per axis) or the mean squares per axis. The
    service computes the cycle time and the thermal constraint from the measurement, never
    from the model, and moves the optimizer. The body is stored as posted.

    Idempotent: posting cycle k again with the same values answers the same outcome and
    stores nothing; other values for a recorded cycle are a 409. A post for another cycle
    than the pending one is a 409 naming the pending cycle. An invalid measurement
    (non-finite, wrong axis count, traces of unequal length, non-increasing timestamps,
    traces not covering the cycle time, non-positive cycle time) is a 422 naming the field,
    and nothing is stored. A paused session still takes the measurement of the cycle it had
    handed out; an ended or cancelled one takes none.

    Args:
        session_id (int):
        body (AbortedMeasurement | CompletedMeasurement): What the gateway measured while running
            a cycle, tagged by `status`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MeasurementOutcome | Problem]
    """

    kwargs = _get_kwargs(
        session_id=session_id,
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
    body: AbortedMeasurement | CompletedMeasurement,
) -> MeasurementOutcome | Problem | None:
    """The measurement of the pending cycle

     What the cell measured while running the pending cycle: its cycle time and either raw
    traces (timestamps, torque and velocity per axis) or the mean squares per axis. The
    service computes the cycle time and the thermal constraint from the measurement, never
    from the model, and moves the optimizer. The body is stored as posted.

    Idempotent: posting cycle k again with the same values answers the same outcome and
    stores nothing; other values for a recorded cycle are a 409. A post for another cycle
    than the pending one is a 409 naming the pending cycle. An invalid measurement
    (non-finite, wrong axis count, traces of unequal length, non-increasing timestamps,
    traces not covering the cycle time, non-positive cycle time) is a 422 naming the field,
    and nothing is stored. A paused session still takes the measurement of the cycle it had
    handed out; an ended or cancelled one takes none.

    Args:
        session_id (int):
        body (AbortedMeasurement | CompletedMeasurement): What the gateway measured while running
            a cycle, tagged by `status`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MeasurementOutcome | Problem
    """

    return sync_detailed(
        session_id=session_id,
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
    body: AbortedMeasurement | CompletedMeasurement,
) -> Response[MeasurementOutcome | Problem]:
    """The measurement of the pending cycle

     What the cell measured while running the pending cycle: its cycle time and either raw
    traces (timestamps, torque and velocity per axis) or the mean squares per axis. The
    service computes the cycle time and the thermal constraint from the measurement, never
    from the model, and moves the optimizer. The body is stored as posted.

    Idempotent: posting cycle k again with the same values answers the same outcome and
    stores nothing; other values for a recorded cycle are a 409. A post for another cycle
    than the pending one is a 409 naming the pending cycle. An invalid measurement
    (non-finite, wrong axis count, traces of unequal length, non-increasing timestamps,
    traces not covering the cycle time, non-positive cycle time) is a 422 naming the field,
    and nothing is stored. A paused session still takes the measurement of the cycle it had
    handed out; an ended or cancelled one takes none.

    Args:
        session_id (int):
        body (AbortedMeasurement | CompletedMeasurement): What the gateway measured while running
            a cycle, tagged by `status`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[MeasurementOutcome | Problem]
    """

    kwargs = _get_kwargs(
        session_id=session_id,
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    session_id: int,
    *,
    client: AuthenticatedClient | Client,
    body: AbortedMeasurement | CompletedMeasurement,
) -> MeasurementOutcome | Problem | None:
    """The measurement of the pending cycle

     What the cell measured while running the pending cycle: its cycle time and either raw
    traces (timestamps, torque and velocity per axis) or the mean squares per axis. The
    service computes the cycle time and the thermal constraint from the measurement, never
    from the model, and moves the optimizer. The body is stored as posted.

    Idempotent: posting cycle k again with the same values answers the same outcome and
    stores nothing; other values for a recorded cycle are a 409. A post for another cycle
    than the pending one is a 409 naming the pending cycle. An invalid measurement
    (non-finite, wrong axis count, traces of unequal length, non-increasing timestamps,
    traces not covering the cycle time, non-positive cycle time) is a 422 naming the field,
    and nothing is stored. A paused session still takes the measurement of the cycle it had
    handed out; an ended or cancelled one takes none.

    Args:
        session_id (int):
        body (AbortedMeasurement | CompletedMeasurement): What the gateway measured while running
            a cycle, tagged by `status`.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        MeasurementOutcome | Problem
    """

    return (
        await asyncio_detailed(
            session_id=session_id,
            client=client,
            body=body,
        )
    ).parsed
