from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem import Problem
from ...models.profile import Profile
from ...models.profile_request import ProfileRequest
from ...types import Response


def _get_kwargs(
    *,
    body: ProfileRequest,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/profiles",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Problem | Profile | None:
    if response.status_code == 200:
        response_200 = Profile.from_dict(response.json())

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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Problem | Profile]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: ProfileRequest,
) -> Response[Problem | Profile]:
    """Generate one profile along one path (stateless)

     The robot and thermal model of a stored cell (`cell_id`) or inline (`robot`, `thermal`);
    one motion (`start` and `end`, or `waypoints` of a C² spline path); a generator:
    `bang_zero_bang` (limits `path`, `joint` or `percent` of the joint limits), `analytic`
    (single axis, §4.1.2), `spline` (§4.2, at most 64 knots and 500 SQP iterations) or
    `convex` (time optimal on a grid of at most 2000 points, at most 200 convex programs);
    the budget p of problem (6) [K·s]: ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_f ≤ p, with
    p = 0 the motion alone, repeated, reaches T_max. Samples every `sample_period` [s], at
    most 20000. A budget no motion meets is a 422 on `budget` naming the limiting point and,
    where one exists, the smallest feasible budget. The cell's joint velocity, acceleration
    and torque limits are enforced unless `joint_limits` is `ignore`: the spline and convex
    generators optimize under them (the binding one is `active_limit`); BANG-zero-BANG limits or an
    analytic
    optimum over one are a 422 on `joint_limits` with the member `limit` (joint, quantity,
    exact peak, limit, time). Peaks are maxima of the law, Coulomb friction included at
    t = 0⁺ and t_f⁻; `joint_limits.exceeded` lists every limit the profile exceeds.

    Args:
        body (ProfileRequest): A member that is null counts as absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Profile]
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
    body: ProfileRequest,
) -> Problem | Profile | None:
    """Generate one profile along one path (stateless)

     The robot and thermal model of a stored cell (`cell_id`) or inline (`robot`, `thermal`);
    one motion (`start` and `end`, or `waypoints` of a C² spline path); a generator:
    `bang_zero_bang` (limits `path`, `joint` or `percent` of the joint limits), `analytic`
    (single axis, §4.1.2), `spline` (§4.2, at most 64 knots and 500 SQP iterations) or
    `convex` (time optimal on a grid of at most 2000 points, at most 200 convex programs);
    the budget p of problem (6) [K·s]: ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_f ≤ p, with
    p = 0 the motion alone, repeated, reaches T_max. Samples every `sample_period` [s], at
    most 20000. A budget no motion meets is a 422 on `budget` naming the limiting point and,
    where one exists, the smallest feasible budget. The cell's joint velocity, acceleration
    and torque limits are enforced unless `joint_limits` is `ignore`: the spline and convex
    generators optimize under them (the binding one is `active_limit`); BANG-zero-BANG limits or an
    analytic
    optimum over one are a 422 on `joint_limits` with the member `limit` (joint, quantity,
    exact peak, limit, time). Peaks are maxima of the law, Coulomb friction included at
    t = 0⁺ and t_f⁻; `joint_limits.exceeded` lists every limit the profile exceeds.

    Args:
        body (ProfileRequest): A member that is null counts as absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Profile
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: ProfileRequest,
) -> Response[Problem | Profile]:
    """Generate one profile along one path (stateless)

     The robot and thermal model of a stored cell (`cell_id`) or inline (`robot`, `thermal`);
    one motion (`start` and `end`, or `waypoints` of a C² spline path); a generator:
    `bang_zero_bang` (limits `path`, `joint` or `percent` of the joint limits), `analytic`
    (single axis, §4.1.2), `spline` (§4.2, at most 64 knots and 500 SQP iterations) or
    `convex` (time optimal on a grid of at most 2000 points, at most 200 convex programs);
    the budget p of problem (6) [K·s]: ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_f ≤ p, with
    p = 0 the motion alone, repeated, reaches T_max. Samples every `sample_period` [s], at
    most 20000. A budget no motion meets is a 422 on `budget` naming the limiting point and,
    where one exists, the smallest feasible budget. The cell's joint velocity, acceleration
    and torque limits are enforced unless `joint_limits` is `ignore`: the spline and convex
    generators optimize under them (the binding one is `active_limit`); BANG-zero-BANG limits or an
    analytic
    optimum over one are a 422 on `joint_limits` with the member `limit` (joint, quantity,
    exact peak, limit, time). Peaks are maxima of the law, Coulomb friction included at
    t = 0⁺ and t_f⁻; `joint_limits.exceeded` lists every limit the profile exceeds.

    Args:
        body (ProfileRequest): A member that is null counts as absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Problem | Profile]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: ProfileRequest,
) -> Problem | Profile | None:
    """Generate one profile along one path (stateless)

     The robot and thermal model of a stored cell (`cell_id`) or inline (`robot`, `thermal`);
    one motion (`start` and `end`, or `waypoints` of a C² spline path); a generator:
    `bang_zero_bang` (limits `path`, `joint` or `percent` of the joint limits), `analytic`
    (single axis, §4.1.2), `spline` (§4.2, at most 64 knots and 500 SQP iterations) or
    `convex` (time optimal on a grid of at most 2000 points, at most 200 convex programs);
    the budget p of problem (6) [K·s]: ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_f ≤ p, with
    p = 0 the motion alone, repeated, reaches T_max. Samples every `sample_period` [s], at
    most 20000. A budget no motion meets is a 422 on `budget` naming the limiting point and,
    where one exists, the smallest feasible budget. The cell's joint velocity, acceleration
    and torque limits are enforced unless `joint_limits` is `ignore`: the spline and convex
    generators optimize under them (the binding one is `active_limit`); BANG-zero-BANG limits or an
    analytic
    optimum over one are a 422 on `joint_limits` with the member `limit` (joint, quantity,
    exact peak, limit, time). Peaks are maxima of the law, Coulomb friction included at
    t = 0⁺ and t_f⁻; `joint_limits.exceeded` lists every limit the profile exceeds.

    Args:
        body (ProfileRequest): A member that is null counts as absent.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Problem | Profile
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
