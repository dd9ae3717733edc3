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
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from bridgevbi.bridge.modal import ModalBridge

if TYPE_CHECKING:  # for the annotations only: problem.py is the solvers' side
    from bridgevbi.solve.problem import SolverResult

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
