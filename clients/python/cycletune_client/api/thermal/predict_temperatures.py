from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.prediction import Prediction
from ...models.prediction_request import PredictionRequest
from ...models.problem import Problem
from ...types import Response


def _get_kwargs(
    cell_id: int,
    *,
    body: PredictionRequest,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/cells/{cell_id}/thermal-prediction".format(
            cell_id=quote(str(cell_id), safe=""),
        ),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Prediction | Problem | None:
    if response.status_code == 200:
        response_200 = Prediction.from_dict(response.json())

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
) -> Response[Prediction | Problem]:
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
    body: PredictionRequest,
) -> Response[Prediction | Problem]:
    """Stabilized temperatures of a cycle repeated forever (duty monitor)

     From a cycle's measured traces (shared timestamps, increasing, not necessarily uniform;
    torque and velocity per axis) or its mean squares, eq. (1) of the cell's thermal model
    gives the stabilized temperature of each point, the margin T_max − T [K], and, when the
    cycle time is known, the constraint of eq. (7), −margin·t_c [K·s] (≤ 0 is admissible).
    Give `trace` or `mean_squares`, not both.

    A trace is read as samples of signals that are linear between samples; the default
    quadrature, `linear_interpolant`, integrates their squares exactly on any spacing and is
    never negative. `simpson` is accepted for evenly spaced timestamps only (every step within
    1e-6 of the mean step), a 422 on `quadrature` otherwise. Plausible magnitudes, a 422
    naming the field outside them: trace span and `duration` ≤ 1e6 s, |torque| ≤ 1e6 N·m,
    |velocity| ≤ 1e6 rad/s, mean squares ≤ 1e12 (N²·m² or rad²/s²).

    Args:
        cell_id (int):
        body (PredictionRequest): The cycle's `trace`, or its `mean_squares`; a member that is
            null counts as absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Prediction | Problem]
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
    body: PredictionRequest,
) -> Prediction | Problem | None:
    """Stabilized temperatures of a cycle repeated forever (duty monitor)

     From a cycle's measured traces (shared timestamps, increasing, not necessarily uniform;
    torque and velocity per axis) or its mean squares, eq. (1) of the cell's thermal model
    gives the stabilized temperature of each point, the margin T_max − T [K], and, when the
    cycle time is known, the constraint of eq. (7), −margin·t_c [K·s] (≤ 0 is admissible).
    Give `trace` or `mean_squares`, not both.

    A trace is read as samples of signals that are linear between samples; the default
    quadrature, `linear_interpolant`, integrates their squares exactly on any spacing and is
    never negative. `simpson` is accepted for evenly spaced timestamps only (every step within
    1e-6 of the mean step), a 422 on `quadrature` otherwise. Plausible magnitudes, a 422
    naming the field outside them: trace span and `duration` ≤ 1e6 s, |torque| ≤ 1e6 N·m,
    |velocity| ≤ 1e6 rad/s, mean squares ≤ 1e12 (N²·m² or rad²/s²).

    Args:
        cell_id (int):
        body (PredictionRequest): The cycle's `trace`, or its `mean_squares`; a member that is
            null counts as absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Prediction | Problem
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
    body: PredictionRequest,
) -> Response[Prediction | Problem]:
    """Stabilized temperatures of a cycle repeated forever (duty monitor)

     From a cycle's measured traces (shared timestamps, increasing, not necessarily uniform;
    torque and velocity per axis) or its mean squares, eq. (1) of the cell's thermal model
    gives the stabilized temperature of each point, the margin T_max − T [K], and, when the
    cycle time is known, the constraint of eq. (7), −margin·t_c [K·s] (≤ 0 is admissible).
    Give `trace` or `mean_squares`, not both.

    A trace is read as samples of signals that are linear between samples; the default
    quadrature, `linear_interpolant`, integrates their squares exactly on any spacing and is
    never negative. `simpson` is accepted for evenly spaced timestamps only (every step within
    1e-6 of the mean step), a 422 on `quadrature` otherwise. Plausible magnitudes, a 422
    naming the field outside them: trace span and `duration` ≤ 1e6 s, |torque| ≤ 1e6 N·m,
    |velocity| ≤ 1e6 rad/s, mean squares ≤ 1e12 (N²·m² or rad²/s²).

    Args:
        cell_id (int):
        body (PredictionRequest): The cycle's `trace`, or its `mean_squares`; a member that is
            null counts as absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Prediction | Problem]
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
    body: PredictionRequest,
) -> Prediction | Problem | None:
    """Stabilized temperatures of a cycle repeated forever (duty monitor)

     From a cycle's measured traces (shared timestamps, increasing, not necessarily uniform;
    torque and velocity per axis) or its mean squares, eq. (1) of the cell's thermal model
    gives the stabilized temperature of each point, the margin T_max − T [K], and, when the
    cycle time is known, the constraint of eq. (7), −margin·t_c [K·s] (≤ 0 is admissible).
    Give `trace` or `mean_squares`, not both.

    A trace is read as samples of signals that are linear between samples; the default
    quadrature, `linear_interpolant`, integrates their squares exactly on any spacing and is
    never negative. `simpson` is accepted for evenly spaced timestamps only (every step within
    1e-6 of the mean step), a 422 on `quadrature` otherwise. Plausible magnitudes, a 422
    naming the field outside them: trace span and `duration` ≤ 1e6 s, |torque| ≤ 1e6 N·m,
    |velocity| ≤ 1e6 rad/s, mean squares ≤ 1e12 (N²·m² or rad²/s²).

    Args:
        cell_id (int):
        body (PredictionRequest): The cycle's `trace`, or its `mean_squares`; a member that is
            null counts as absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Prediction | Problem
    """

    return (
        await asyncio_detailed(
            cell_id=cell_id,
            client=client,
            body=body,
        )
    ).parsed
