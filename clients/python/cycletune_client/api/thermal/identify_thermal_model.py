from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.identification import Identification
from ...models.identification_request import IdentificationRequest
from ...models.problem import Problem
from ...types import UNSET, Response, Unset


def _get_kwargs(
    cell_id: int,
    *,
    body: IdentificationRequest,
    apply: bool | Unset = False,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    params: dict[str, Any] = {}

    params["apply"] = apply

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/cells/{cell_id}/thermal-identification".format(
            cell_id=quote(str(cell_id), safe=""),
        ),
        "params": params,
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Identification | Problem | None:
    if response.status_code == 200:
        response_200 = Identification.from_dict(response.json())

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
) -> Response[Identification | Problem]:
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
    body: IdentificationRequest,
    apply: bool | Unset = False,
) -> Response[Identification | Problem]:
    """Fit the cell's thermal model to calibration runs

     Least squares of eq. (1) over the runs, per point j: ΔT_rj = Σ_k A_jk·I_rk + B_jk·V_rk + γ_j
    with ΔT_rj = stabilized − ambient temperature of run r. Returns A, B, γ with Student-t
    intervals at `confidence`, the mean relative prediction error, and a warning for every
    interval containing zero. Needs at least 2·axes + 2 runs whose mean squares of torque and
    velocity vary independently; fewer, or dependent runs, are a 422 saying how many are
    needed. With `apply=true` the fitted A, B, γ replace the cell's (ambient and maximum
    temperatures kept) in the same transaction; otherwise nothing is written.

    Args:
        cell_id (int):
        apply (bool | Unset):  Default: False.
        body (IdentificationRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Identification | Problem]
    """

    kwargs = _get_kwargs(
        cell_id=cell_id,
        body=body,
        apply=apply,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
    body: IdentificationRequest,
    apply: bool | Unset = False,
) -> Identification | Problem | None:
    """Fit the cell's thermal model to calibration runs

     Least squares of eq. (1) over the runs, per point j: ΔT_rj = Σ_k A_jk·I_rk + B_jk·V_rk + γ_j
    with ΔT_rj = stabilized − ambient temperature of run r. Returns A, B, γ with Student-t
    intervals at `confidence`, the mean relative prediction error, and a warning for every
    interval containing zero. Needs at least 2·axes + 2 runs whose mean squares of torque and
    velocity vary independently; fewer, or dependent runs, are a 422 saying how many are
    needed. With `apply=true` the fitted A, B, γ replace the cell's (ambient and maximum
    temperatures kept) in the same transaction; otherwise nothing is written.

    Args:
        cell_id (int):
        apply (bool | Unset):  Default: False.
        body (IdentificationRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Identification | Problem
    """

    return sync_detailed(
        cell_id=cell_id,
        client=client,
        body=body,
        apply=apply,
    ).parsed


async def asyncio_detailed(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
    body: IdentificationRequest,
    apply: bool | Unset = False,
) -> Response[Identification | Problem]:
    """Fit the cell's thermal model to calibration runs

     Least squares of eq. (1) over the runs, per point j: ΔT_rj = Σ_k A_jk·I_rk + B_jk·V_rk + γ_j
    with ΔT_rj = stabilized − ambient temperature of run r. Returns A, B, γ with Student-t
    intervals at `confidence`, the mean relative prediction error, and a warning for every
    interval containing zero. Needs at least 2·axes + 2 runs whose mean squares of torque and
    velocity vary independently; fewer, or dependent runs, are a 422 saying how many are
    needed. With `apply=true` the fitted A, B, γ replace the cell's (ambient and maximum
    temperatures kept) in the same transaction; otherwise nothing is written.

    Args:
        cell_id (int):
        apply (bool | Unset):  Default: False.
        body (IdentificationRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Identification | Problem]
    """

    kwargs = _get_kwargs(
        cell_id=cell_id,
        body=body,
        apply=apply,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    cell_id: int,
    *,
    client: AuthenticatedClient | Client,
    body: IdentificationRequest,
    apply: bool | Unset = False,
) -> Identification | Problem | None:
    """Fit the cell's thermal model to calibration runs

     Least squares of eq. (1) over the runs, per point j: ΔT_rj = Σ_k A_jk·I_rk + B_jk·V_rk + γ_j
    with ΔT_rj = stabilized − ambient temperature of run r. Returns A, B, γ with Student-t
    intervals at `confidence`, the mean relative prediction error, and a warning for every
    interval containing zero. Needs at least 2·axes + 2 runs whose mean squares of torque and
    velocity vary independently; fewer, or dependent runs, are a 422 saying how many are
    needed. With `apply=true` the fitted A, B, γ replace the cell's (ambient and maximum
    temperatures kept) in the same transaction; otherwise nothing is written.

    Args:
        cell_id (int):
        apply (bool | Unset):  Default: False.
        body (IdentificationRequest):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Identification | Problem
    """

    return (
        await asyncio_detailed(
            cell_id=cell_id,
            client=client,
            body=body,
            apply=apply,
        )
    ).parsed
