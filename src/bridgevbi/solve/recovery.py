"""Bridge responses at output stations from the modal solution and the contact forces.

Displacement and bending moment use the mode-acceleration method wherever the model has
static influence lines at the output stations (built-in beams, whose output stations are
mesh nodes; imported models at the stations where they give them):

    R(x, t) = Σ_c I_R(x; x_c) P_c(t) − Σ_n R_n(x) (q̈_n + 2 ζ_n ω_n q̇_n) / ω_n²        (1)

(see :mod:`bridgevbi.bridge`; R_n for moment is the moment shape, or without one the
modal moment from the influence lines, eq. (3) there), otherwise the plain modal sum
R = Σ_n R_n(x) q_n.  Velocity
and acceleration are modal sums Σ φ_n q̇_n and Σ φ_n q̈_n.  The static response of the
same event is eq. (1)'s first term with the static axle loads W_c (or, without influence
lines, the truncated modal static solution), and the dynamic amplification factor

    DAF(x) = max_t |R_dyn(x, t)| / max_t |R_static(x, t)|                              (2)

Signs: displacement and its rates positive upward, sagging moment positive.

:func:`bridge_responses` gives every response of the event Dataset; :func:`deck_responses`
the displacement and moment alone (a study's samples), with the same arithmetic, one
contact at a time and with a static response (:class:`StaticResponse`) that the samples of
one traffic event can share.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from bridgevbi.bridge.modal import ModalBridge
from bridgevbi.solve.superposition import HERMITE, LINEAR, add_influence

if TYPE_CHECKING:  # for the annotations only: problem.py is the solvers' side
    from bridgevbi.solve.problem import ContactPattern, SolverResult

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]


def contact_positions(
    front_position: FloatArray, direction: FloatArray, contact_offset: FloatArray, con_ptr: IntArray
) -> FloatArray:
    """Contact x [m] over time, shape (n_t, C)."""
    out = np.empty((front_position.shape[0], contact_offset.size))
    for i in range(con_ptr.size - 1):
        c0, c1 = con_ptr[i], con_ptr[i + 1]
        out[:, c0:c1] = front_position[:, i : i + 1] + direction[i] * contact_offset[None, c0:c1]
    return out


def _loads_on_deck(
    bridge: ModalBridge, positions: FloatArray, forces: FloatArray
) -> tuple[FloatArray, BoolArray]:
    """Forces with the contacts off the deck (or inactive) set to zero."""
    on = (positions >= bridge.start) & (positions <= bridge.end) & np.isfinite(forces)
    return np.where(on, forces, 0.0), on


def static_parts(
    bridge: ModalBridge,
    response: str,
    stations: FloatArray,
    positions: FloatArray,
    force_sets: Sequence[FloatArray],
    contact_lane: IntArray,
) -> list[FloatArray]:
    """Σ_c I_R(x; x_c(t)) P_c(t) over the contacts on the deck, shape (n_t, n_st), for each
    of several force histories at the same contact positions.

    The influence ordinates, the costly part, are evaluated once per contact and applied
    to each of ``force_sets`` (the dynamic contact forces and the static axle loads of
    one event). Each contact is evaluated only over the steps from its first to its last
    on the deck (elsewhere its term is zero): in a long platoon a contact spends a tenth
    of the event on the deck. The contacts on the deck are those of the first force set
    (all sets are NaN at the same steps, while a vehicle is not simulated)."""
    first, on = _loads_on_deck(bridge, positions, force_sets[0])
    loads = [first] + [np.where(on, f, 0.0) for f in force_sets[1:]]
    outs = [np.zeros((positions.shape[0], len(stations))) for _ in force_sets]
    for c in range(positions.shape[1]):
        steps = np.flatnonzero(on[:, c])
        if steps.size == 0:
            continue
        window = slice(steps[0], steps[-1] + 1)
        il = bridge.influence_line(response, int(contact_lane[c]), stations, positions[window, c])
        for out, f in zip(outs, loads):
            out[window] += il * f[window, c : c + 1]
    return outs


def modal_static(
    bridge: ModalBridge,
    response: str,
    lane_out: int,
    stations: FloatArray,
    positions: FloatArray,
    forces: FloatArray,
    contact_lane: IntArray,
) -> FloatArray:
    """Truncated modal static response Σ_n R_n(x) f_n / ω_n², f_n = −Σ_c φ_n(x_c) P_c."""
    f, _ = _loads_on_deck(bridge, positions, forces)
    fn = np.zeros((positions.shape[0], bridge.n_modes))
    for c in range(positions.shape[1]):
        phi = bridge.shape_at(int(contact_lane[c]), positions[:, c])
        fn -= phi * f[:, c : c + 1]
    rn = bridge.modal_response_at(response, lane_out, stations)
    static: FloatArray = (fn / bridge.circular_frequency**2) @ rn.T
    return static


def bridge_responses(
    bridge: ModalBridge,
    result: SolverResult,
    stations: ArrayLike,
    lane_out: int,
    positions: FloatArray,
    contact_lane: IntArray,
    static_force: ArrayLike,
    method: str = "mode_acceleration",
) -> dict[str, Any]:
    """Dynamic and static responses at ``stations`` [m] of lane ``lane_out``.

    Returns
    -------
    dict of arrays (n_t, n_st): ``displacement`` [m], ``velocity`` [m/s], ``acceleration``
    [m/s²], ``bending_moment`` [N m], ``static_displacement``, ``static_bending_moment``;
    and ``recovery`` {response: "mode_acceleration" | "modal_sum"}.
    """
    stations = np.asarray(stations, float)
    omega2 = bridge.circular_frequency**2
    two_zeta_omega = 2 * bridge.damping_ratio * bridge.circular_frequency
    W = np.broadcast_to(static_force, positions.shape)
    W = np.where(np.isfinite(result.contact_force), W, np.nan)
    phi_out = bridge.modal_response_at("displacement", lane_out, stations)
    out: dict[str, Any] = {
        "velocity": result.q_velocity @ phi_out.T,
        "acceleration": result.q_acceleration @ phi_out.T,
        "recovery": {},
    }
    for response in ("displacement", "bending_moment"):
        if not bridge.has_modal_response(response, stations):
            out[response] = np.full((positions.shape[0], stations.size), np.nan)
            out[f"static_{response}"] = out[response].copy()
            out["recovery"][response] = "unavailable"
            continue
        if method == "mode_acceleration" and bridge.has_influence(response, stations):
            rn = bridge.modal_response_at(response, lane_out, stations)
            inertial = (result.q_acceleration + two_zeta_omega * result.q_velocity) / omega2
            dynamic, static = static_parts(
                bridge, response, stations, positions, (result.contact_force, W), contact_lane
            )
            out[response] = dynamic - inertial @ rn.T
            out[f"static_{response}"] = static
            out["recovery"][response] = "mode_acceleration"
        else:
            rn = bridge.modal_response_at(response, lane_out, stations)
            out[response] = result.q @ rn.T
            out[f"static_{response}"] = modal_static(
                bridge, response, lane_out, stations, positions, W, contact_lane
            )
            out["recovery"][response] = "modal_sum"
    return out


#: Stand-ins for the static arguments of add_influence when the static part is reused.
_NO_WEIGHT = np.zeros(0)
_NO_STATIC = np.zeros((0, 0))


@dataclass(frozen=True)
class StaticResponse:
    """The static displacement and bending moment of an event (:func:`deck_responses`).

    They depend on the bridge, the stations, the contacts' positions and static loads (the
    event's set-up) and on the steps at which each contact was simulated, not on the road:
    the samples of one traffic event on different roads share them.

    Attributes
    ----------
    values : dict
        ``{response: ndarray (n_t, n_st)}`` for the responses recovered from the model
        (``displacement`` [m], ``bending_moment`` [N m]).
    simulated : ContactPattern
        Where the contact forces they were computed with were simulated: their windows and
        the steps at which they are finite (:meth:`~bridgevbi.solve.problem.ContactPattern.matches`).
    """

    values: dict[str, FloatArray]
    simulated: ContactPattern


def deck_responses(
    bridge: ModalBridge,
    result: SolverResult,
    stations: ArrayLike,
    lane_out: int,
    front_position: FloatArray,
    direction: FloatArray,
    contact_offset: FloatArray,
    con_ptr: IntArray,
    contact_lane: IntArray,
    static_force: ArrayLike,
    method: str = "mode_acceleration",
    static: StaticResponse | None = None,
) -> tuple[dict[str, Any], StaticResponse, NDArray[np.int64]]:
    """Displacement and bending moment at ``stations`` [m] and their static counterparts,
    equal bit for bit to those of :func:`bridge_responses` (the same operations in the same
    order), without the velocity and acceleration and without the (n_t, C) arrays of
    contact positions and loads: each contact's positions are formed in turn.

    Parameters
    ----------
    bridge, result, stations, lane_out, contact_lane, static_force, method
        As :func:`bridge_responses`.
    front_position : ndarray (n_t, V)
        x of each vehicle's front axle [m].
    direction : ndarray (V,)
        ±1.
    contact_offset : ndarray (C,)
        Offset of each contact behind the front axle along the travel [m].
    con_ptr : ndarray (V+1,)
        Each vehicle's contacts.
    static : StaticResponse, optional
        The static response of another sample of the same set-up (bridge, stations,
        vehicles and motions; the caller vouches for that). Reused when its contacts were
        simulated at the same steps as in ``result``, else computed again.

    Returns
    -------
    responses : dict
        Arrays (n_t, n_st): ``displacement`` [m], ``bending_moment`` [N m],
        ``static_displacement``, ``static_bending_moment``; and ``recovery``
        {response: "mode_acceleration" | "modal_sum" | "unavailable"}.
    static : StaticResponse
        The static response used (``static`` when reused).
    vehicles_on_deck : ndarray (n_t,) int
        Vehicles with a contact on the deck [bridge.start, bridge.end] at each step,
        simulated or not.
    """
    stations = np.asarray(stations, float)
    forces = result.contact_forces
    W = np.broadcast_to(np.asarray(static_force, float), (forces.n_contacts,))
    n_t, n_st = forces.n_steps, stations.size
    reuse = static is not None and static.simulated.matches(forces)
    recovery: dict[str, str] = {}
    for response in ("displacement", "bending_moment"):
        if not bridge.has_modal_response(response, stations):
            recovery[response] = "unavailable"
        elif method == "mode_acceleration" and bridge.has_influence(response, stations):
            recovery[response] = "mode_acceleration"
        else:
            recovery[response] = "modal_sum"
    lines = [r for r in recovery if recovery[r] == "mode_acceleration"]
    dynamic = {r: np.zeros((n_t, n_st)) for r in lines}
    statics: dict[str, FloatArray] = (
        dict(static.values) if reuse and static is not None else {r: np.zeros((n_t, n_st)) for r in lines}
    )
    # f_n = −Σ_c φ_n(x_c) W_c of the truncated modal static solution (modal sums only)
    fn = np.zeros((n_t, bridge.n_modes)) if not reuse and "modal_sum" in recovery.values() else None
    tables: dict[tuple[str, int], tuple[bool, FloatArray, FloatArray, FloatArray]] = {}
    vehicles_on_deck = np.zeros(n_t, dtype=np.int64)
    for i in range(con_ptr.size - 1):
        c0, c1 = int(con_ptr[i]), int(con_ptr[i + 1])
        # the vehicle's positions contiguous, one vehicle at a time (a copy of all of them,
        # transposed, was 9 MB for a 100-vehicle event)
        row = np.ascontiguousarray(front_position[:, i])
        if fn is None:
            # only the steps where the front axle is within reach of the deck can have a
            # contact on it (1 m beyond the farthest contact: far more than any rounding)
            reach = float(np.max(np.abs(direction[i] * contact_offset[c0:c1]), initial=0.0)) + 1.0
            near = np.flatnonzero((row >= bridge.start - reach) & (row <= bridge.end + reach))
            if near.size == 0:
                continue
            span = slice(int(near[0]), int(near[-1]) + 1)
        else:
            span = slice(0, n_t)  # the modal static sum takes every step, as modal_static
        first = span.start
        vehicle_on_deck = np.zeros(span.stop - span.start, dtype=bool)
        for c in range(c0, c1):
            x = row[span] + direction[i] * contact_offset[c]
            deck = (x >= bridge.start) & (x <= bridge.end)
            vehicle_on_deck |= deck
            # the steps of the span at which the contact was simulated (finite force)
            f_first, f_values = forces.window(c)
            on = np.zeros(deck.size, dtype=bool)
            lo, hi = max(span.start, f_first), min(span.stop, f_first + f_values.size)
            if hi > lo:
                on[lo - span.start : hi - span.start] = np.isfinite(f_values[lo - f_first : hi - f_first])
            on &= deck
            lane = int(contact_lane[c])
            if fn is not None:
                fn -= bridge.shape_at(lane, x) * np.where(on, W[c], 0.0)[:, None]
            if not lines:
                continue
            steps = np.flatnonzero(on)
            if steps.size == 0:
                continue
            local = slice(int(steps[0]), int(steps[-1]) + 1)
            window = slice(first + local.start, first + local.stop)
            load = np.where(on[local], f_values[window.start - f_first : window.stop - f_first], 0.0)
            weight = np.where(on[local], W[c], 0.0) if not reuse else None
            for response in lines:
                key = (response, lane)
                if key not in tables:
                    tables[key] = bridge.influence_tables(response, lane, stations)
                hermite, xt, values, slopes = tables[key]
                # Σ_c IL(x_c) P_c and Σ_c IL(x_c) W_c, compiled (numpy's operations, same order)
                add_influence(
                    HERMITE if hermite else LINEAR,
                    xt,
                    values,
                    slopes,
                    np.ascontiguousarray(x[local]),
                    load,
                    weight if weight is not None else _NO_WEIGHT,
                    dynamic[response][window],
                    statics[response][window] if weight is not None else _NO_STATIC,
                    weight is not None,
                )
        vehicles_on_deck[span] += vehicle_on_deck
    omega2 = bridge.circular_frequency**2
    two_zeta_omega = 2 * bridge.damping_ratio * bridge.circular_frequency
    out: dict[str, Any] = {"recovery": recovery}
    for response, how in recovery.items():
        if how == "unavailable":
            out[response] = np.full((n_t, n_st), np.nan)
            out[f"static_{response}"] = out[response].copy()
            continue
        rn = bridge.modal_response_at(response, lane_out, stations)
        if how == "mode_acceleration":
            inertial = (result.q_acceleration + two_zeta_omega * result.q_velocity) / omega2
            out[response] = dynamic[response] - inertial @ rn.T
        else:
            out[response] = result.q @ rn.T
            if fn is not None:
                statics[response] = (fn / bridge.circular_frequency**2) @ rn.T
        out[f"static_{response}"] = statics[response]
    used = static if reuse and static is not None else StaticResponse(statics, forces.pattern())
    return out, used, vehicles_on_deck


def stack_girders(parts: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The responses of several output girders (each a :func:`bridge_responses` or
    :func:`deck_responses` dict of (n_t, n_st) arrays) as one dict of (n_t, n_g, n_st)
    arrays, girders along axis 1; ``recovery`` is the first girder's (every girder of a
    grillage has influence lines, or none has)."""
    out: dict[str, Any] = {"recovery": dict(parts[0]["recovery"])}
    for name in parts[0]:
        if name != "recovery":
            out[name] = np.stack([p[name] for p in parts], axis=1)
    return out


def girder_static(static: StaticResponse, k: int) -> StaticResponse:
    """Girder ``k``'s part of a static response stacked by :func:`stack_girders`."""
    return StaticResponse({r: v[:, k] for r, v in static.values.items()}, static.simulated)


#: A static peak below this fraction of the event's static scale is noise (the moment at a
#: simple support is ~1e-7 N m of round-off where the span's is ~1e6 N m): no DAF there.
NEGLIGIBLE_STATIC = 1e-6


def dynamic_amplification(
    dynamic: FloatArray, static: FloatArray, scale: float | None = None
) -> tuple[FloatArray, BoolArray]:
    """DAF per station, eq. (2): max|dynamic| / max|static| over the event.

    Parameters
    ----------
    dynamic, static : ndarray (n_t, n_st)
        Response histories.
    scale : float, optional
        The event's static scale of this response (for moment W·L, the total static load
        times the deck length [N m]; for displacement the modal static deflection
        W·max φ₁²/ω₁² [m]). A station whose static peak is below
        :data:`NEGLIGIBLE_STATIC` of it, or of the largest static peak over the stations,
        gets NaN: the ratio of two round-off values means nothing.

    Returns
    -------
    daf : ndarray (n_st,)
    negligible : ndarray (n_st,) bool
        The stations made NaN for a negligible (or zero) static effect.
    """
    n_st = np.shape(dynamic)[1:]
    if np.all(np.isnan(dynamic)) or np.all(np.isnan(static)):
        return np.full(n_st, np.nan), np.ones(n_st, dtype=bool)
    num = np.nanmax(np.abs(dynamic), axis=0)
    den = np.nanmax(np.abs(static), axis=0)
    reference = np.nanmax(den)
    if scale is not None and np.isfinite(scale):
        reference = max(reference, float(scale))
    negligible = ~(den > NEGLIGIBLE_STATIC * reference)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(negligible, np.nan, num / den), negligible
