"""What a solver reads and what it returns.

A :class:`Problem` is one event made of arrays (the bridge's frequencies, damping and mode
shapes on a grid, each vehicle's position in time and its lane, the road elevation of every
lane on a uniform grid); a :class:`SolverResult` holds the modal coordinates of the bridge,
the vehicle DOFs and the contact forces at every step.  Units are SI throughout; the signs
are those of :mod:`bridgevbi.bridge.modal` (deck displacement positive upward, contact
force compression positive) and :mod:`bridgevbi.vehicles.model`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

FloatArray: TypeAlias = NDArray[np.float64]
IntArray: TypeAlias = NDArray[np.int64]
BoolArray: TypeAlias = NDArray[np.bool_]


@dataclass(frozen=True)
class Problem:
    """Everything the kernels need, as flat arrays.

    Attributes (V vehicles, C contacts in all, n_t time steps)
    ----------
    time_step : float [s]
    n_steps : int (number of time points, t = 0 … (n_steps−1) Δt)
    grid_x, mode_shape, mode_slope, omega, zeta : bridge (see ModalBridge) [m], [kg^-1/2],
        [kg^-1/2 m^-1], [rad/s], [-]
    road_x0, road_dx, road_elevation : road grid start [m], spacing [m], (n_lanes, n_r) [m]
    lane : (V,) int, front_position, front_velocity : (n_t, V) [m], [m/s] signed dx/dt,
    direction : (V,) ±1, active : (n_t, V) bool
    dof_ptr, con_ptr : (V+1,) int offsets of each vehicle's DOFs and contacts
    contact_offset, contact_stiffness, contact_damping, static_force : (C,)
    contact_line : (C,) int or None, the row of ``mode_shape``/``mode_slope`` (the wheel
        line) each contact runs on; None: its vehicle's lane (a planar deck)
    contact_road : (C,) int or None, the row of ``road_elevation`` under each contact;
        None: its vehicle's lane
    contact_pair : (C,) int or None, for a lateral contact (its rows of ``mode_shape`` the
        deck's lateral displacement, its road row flat) the vertical contact of its wheel,
        -1 for a vertical contact; None: every contact vertical

    The vehicles' matrices are not stored here: the solvers take the list of
    :class:`~bridgevbi.vehicles.VehicleModel` and flatten the blocks they need.
    """

    time_step: float
    n_steps: int
    grid_x: FloatArray
    mode_shape: FloatArray
    mode_slope: FloatArray
    omega: FloatArray
    zeta: FloatArray
    road_x0: float
    road_dx: float
    road_elevation: FloatArray
    lane: IntArray
    front_position: FloatArray
    front_velocity: FloatArray
    direction: FloatArray
    active: BoolArray
    dof_ptr: IntArray
    con_ptr: IntArray
    contact_offset: FloatArray
    contact_stiffness: FloatArray
    contact_damping: FloatArray
    static_force: FloatArray
    contact_line: IntArray | None = None
    contact_road: IntArray | None = None
    contact_pair: IntArray | None = None

    @property
    def n_modes(self) -> int:
        return int(self.omega.size)

    @property
    def n_vehicles(self) -> int:
        return int(self.lane.size)

    def contact_lanes(self) -> IntArray:
        """Each contact's vehicle lane, (C,)."""
        return np.repeat(self.lane, np.diff(self.con_ptr)).astype(np.int64)

    @property
    def line_of_contact(self) -> IntArray:
        """``contact_line``, or each contact's vehicle lane when it is None."""
        return self.contact_lanes() if self.contact_line is None else self.contact_line

    @property
    def pair_of_contact(self) -> IntArray:
        """``contact_pair``, or -1 for every contact when it is None (all vertical)."""
        if self.contact_pair is None:
            return np.full(self.contact_offset.size, -1, dtype=np.int64)
        return np.asarray(self.contact_pair, dtype=np.int64)

    @property
    def vertical_contacts(self) -> BoolArray:
        """(C,) whether each contact is vertical (a tyre on the road; not a lateral one)."""
        return self.pair_of_contact < 0

    @property
    def road_of_contact(self) -> IntArray:
        """``contact_road``, or each contact's vehicle lane when it is None."""
        return self.contact_lanes() if self.contact_road is None else self.contact_road


@dataclass(frozen=True)
class ContactForces:
    """The contact forces of an event [N], each contact over its vehicle's window only.

    A vehicle takes part in a few of an event's steps (17 % of them for a vehicle of a
    100-vehicle TVDUM platoon), so a dense (n_t, C) history is mostly NaN: 34 MB for that
    platoon, against 6 MB for the windows.  Contact c's forces at steps
    ``first[c] … first[c] + count[c] − 1`` are ``values[start[c] : start[c] + count[c]]``,
    compression positive; the window runs from its vehicle's first active step to its last
    (NaN at any inactive step between them, as in the dense form).

    Attributes
    ----------
    values : ndarray (Σ count,) [N]
    start, first, count : ndarray (C,) int
        Offset in ``values``, first step and number of steps of each contact's window.
    n_steps : int
        Time points of the event.
    """

    values: FloatArray
    start: IntArray
    first: IntArray
    count: IntArray
    n_steps: int

    @staticmethod
    def layout(active: BoolArray, con_ptr: IntArray) -> tuple[IntArray, IntArray, IntArray]:
        """``(start, first, count)`` of the windows for the vehicles' ``active`` (n_t, V)
        steps and contacts ``con_ptr`` (V+1,): every contact of a vehicle gets the span
        from its first active step to its last (none for a vehicle never active)."""
        active = np.asarray(active, dtype=bool)
        n_contacts: IntArray = np.diff(np.asarray(con_ptr, dtype=np.int64)).astype(np.int64)
        any_active = active.any(axis=0)
        first_v = np.where(any_active, np.argmax(active, axis=0), 0)
        last_v = np.where(any_active, active.shape[0] - 1 - np.argmax(active[::-1], axis=0), -1)
        count = np.repeat(last_v - first_v + 1, n_contacts).astype(np.int64)
        first = np.repeat(first_v, n_contacts).astype(np.int64)
        start = (np.cumsum(count) - count).astype(np.int64)
        return start, first, count

    @property
    def n_contacts(self) -> int:
        return int(self.start.size)

    def window(self, c: int) -> tuple[int, FloatArray]:
        """Contact ``c``'s first step and its forces over its window [N]."""
        s = int(self.start[c])
        return int(self.first[c]), self.values[s : s + int(self.count[c])]

    def dense(self) -> FloatArray:
        """The (n_t, C) history [N], NaN outside each contact's window."""
        out = np.full((self.n_steps, self.n_contacts), np.nan)
        for c in range(self.n_contacts):
            first, values = self.window(c)
            out[first : first + values.size, c] = values
        return out

    def airborne_steps(self) -> IntArray:
        """Steps with the wheel in the air (force exactly 0, unilateral contact) per
        contact, (C,)."""
        zero = (self.values == 0.0).astype(np.int64)
        cumulative = np.concatenate([[0], np.cumsum(zero)])
        ends = self.start + self.count
        steps: IntArray = cumulative[ends] - cumulative[self.start]
        return steps

    def select(self, keep: BoolArray) -> ContactForces:
        """The contacts where ``keep`` (C,) is true, in their order."""
        idx = np.flatnonzero(keep)
        count = self.count[idx]
        parts = [self.values[self.start[c] : self.start[c] + self.count[c]] for c in idx]
        values = np.concatenate(parts) if parts else np.zeros(0)
        return ContactForces(
            values, (np.cumsum(count) - count).astype(np.int64), self.first[idx], count, self.n_steps
        )

    def pattern(self) -> ContactPattern:
        """Where these forces were simulated: their windows and finite steps."""
        return ContactPattern(self.n_steps, self.start, self.first, self.count, np.isfinite(self.values))


@dataclass(frozen=True)
class ContactPattern:
    """The windows of :class:`ContactForces` and the steps at which their forces are finite
    (a bool per value, an eighth of the forces' memory): what a static response computed
    with those forces depends on besides the event's set-up."""

    n_steps: int
    start: IntArray
    first: IntArray
    count: IntArray
    finite: BoolArray

    def matches(self, forces: ContactForces) -> bool:
        """Whether ``forces`` have the same windows, finite at the same steps."""
        return (
            self.n_steps == forces.n_steps
            and np.array_equal(self.start, forces.start)
            and np.array_equal(self.first, forces.first)
            and np.array_equal(self.count, forces.count)
            and np.array_equal(self.finite, np.isfinite(forces.values))
        )


@dataclass(frozen=True)
class SolverResult:
    """Histories from a solver (n_t time points).

    q, q_velocity, q_acceleration : (n_t, n_modes) modal coordinates [kg^1/2 m] and rates
    z, z_velocity, z_acceleration : (n_t, n_dof_total) vehicle DOFs (NaN while inactive);
        empty (n_t, 0) when vehicle histories were not kept
    contact_forces : ContactForces, compression positive [N], over each vehicle's window;
        ``contact_force`` is their (n_t, C) form, NaN while the vehicle is inactive
    iterations : (n_t,) iterations per step (1 for the non-iterative methods)
    wall_time : float [s] spent in the kernel
    converged : (n_t,) bool, whether the step met the iterative method's tolerance (all
        true for the non-iterative methods)
    modal_solves : dict, optional
        The coupled method's count of steps by how their modal equations were solved
        (:func:`bridgevbi.solve.solvers.modal_solve_counts`); None for the other methods.
    """

    q: FloatArray
    q_velocity: FloatArray
    q_acceleration: FloatArray
    z: FloatArray
    z_velocity: FloatArray
    z_acceleration: FloatArray
    contact_forces: ContactForces
    iterations: IntArray
    wall_time: float
    converged: BoolArray | None = None
    modal_solves: dict[str, int] | None = None

    @cached_property
    def contact_force(self) -> FloatArray:
        """The contact forces as an (n_t, C) history [N], NaN while the vehicle is
        inactive (built once, on first use)."""
        return self.contact_forces.dense()
