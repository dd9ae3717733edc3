r"""Cellular-automaton traffic: Nagel–Schreckenberg with symmetric lane changing.

Model
-----
Each direction of travel is an independent periodic road (a ring) of :math:`L` cells of
length :math:`\Delta x` (7.5 m by default, the space a car takes in a jam) and ``lanes``
parallel lanes, covering approach + bridge + approach (Zhou & Chen 2014: the vehicles
leaving the far approach re-enter the near one, so the number of vehicles of each class is
constant).  A vehicle of length :math:`\ell` occupies :math:`n = \lceil \ell/\Delta x\rceil`
consecutive cells (long vehicles several), its front cell :math:`c` and the :math:`n-1`
cells behind it.  Its speed :math:`v` is in cells per step (one step is 1 s by default) and
is bounded by its class's :math:`v_\max`.  The gap :math:`g` of a vehicle is the number of
empty cells between its front and the rear of the next vehicle ahead in the same lane.

Every time step consists of two parallel sub-steps, each computed from the state at its
start and then applied to all vehicles at once:

1. **Lane changes** (Rickert, Nagel, Schreckenberg & Latour 1996, symmetric rule set, as in
   TVDUM step 6d).  A vehicle moves sideways into a neighbouring lane, keeping its cells, if

   * incentive: :math:`g < l` with :math:`l = v + 1` (it could not accelerate in its lane),
   * and :math:`g_o > l_o = l` (the other lane's gap ahead, from the same front cell, is
     larger),
   * safety: its cells are empty in the other lane and :math:`g_{o,\mathrm{back}} >
     l_{o,\mathrm{back}} = v_\max` (empty cells behind its rear in the other lane; here
     :math:`v_\max` is the largest maximum speed of all classes, the fastest a follower can
     come),
   * and a uniform random number is below :math:`p_\mathrm{change}`.

   The inequalities are Rickert et al.'s strict ones.  The rules are the same towards both
   sides, so neither lane is preferred.  With three or more lanes a vehicle that qualifies
   for both neighbours takes the one with the larger :math:`g_o` (a fair coin on ties), and
   two vehicles entering the same lane from both sides with overlapping cells both stay
   (the only conflict a parallel update can create; rejecting both keeps the rule
   mirror-symmetric).  Two lanes cannot conflict: every target cell was empty in the target
   lane, and vehicles that leave a lane never enter one another's cells.

2. **Nagel–Schreckenberg (1992) motion** in each lane (TVDUM step 6a–c):

   .. math::

       v \leftarrow \min(v + 1,\ v_\max), \qquad v \leftarrow \min(v,\ g), \qquad
       v \leftarrow \max(v - 1,\ 0) \text{ with probability } p, \qquad c \leftarrow c + v.

   The gap is measured to the rear of the leader before it moves, so no vehicle ever
   reaches another one: the cells of all vehicles stay disjoint.

The flow (vehicles per cell per step and lane) is :math:`J = \rho \bar v` with density
:math:`\rho` [veh/cell].  Known results used by the tests: for :math:`p = 0`,
:math:`J = \min(v_\max\rho,\ 1-\rho)` in the steady state; for :math:`v_\max = 1`,
:math:`J = \tfrac12\left[1 - \sqrt{1 - 4(1-p)\rho(1-\rho)}\right]` (Schadschneider &
Schreckenberg 1993); for :math:`v_\max = 5`, :math:`p = 0.5` the maximum flow is about
0.32 near :math:`\rho \approx 0.08`–0.09 (Schadschneider 1999, large systems).

Start and randomness
--------------------
Vehicles are placed uniformly at random without overlap with speed 0 and the classes in a
random order (the class counts follow the shares exactly, by largest remainder), then
``warmup_steps`` steps are run before recording.  All random numbers come from
:class:`numpy.random.Generator` objects seeded by ``numpy.random.SeedSequence(seed)``, one
spawned child per direction (direction +1 the first, -1 the second), so a seed gives the
same traffic on every machine.  The uniforms of each step are drawn in blocks before the
compiled kernel runs, in a fixed layout (step, kind, vehicle), so the result does not depend
on the kernel's loop order.

Output
------
:func:`simulate_automaton` returns one row per vehicle and recorded time: ``time_s`` [s]
(0 at the end of the warm-up), ``vehicle_id`` (unique over both directions),
``direction`` (+1 / -1), ``lane`` (0 … lanes-1; the lane during the move that ended at this
time), ``position_m`` [m], ``cell``, ``speed_mps`` [m/s] and ``class``.  ``position_m`` is
the front of the vehicle, :math:`(u + 1)\Delta x` with :math:`u` the unwrapped front cell
(counted on from its wrapped value ``cell`` at t = 0), so it is a monotone non-decreasing
distance travelled along the road; ``position_m`` modulo the ring length is the position
on the road, 0 at the start of the first approach.  ``speed_mps`` is the displacement of
the step that ended at ``time_s``, divided by the time step.

Sources
-------
* Nagel, K., Schreckenberg, M. (1992). A cellular automaton model for freeway traffic.
  J. Phys. I France 2, 2221–2229.
* Rickert, M., Nagel, K., Schreckenberg, M., Latour, A. (1996). Two lane traffic
  simulations using cellular automata. Physica A 231, 534–550.
* Schadschneider, A., Schreckenberg, M. (1993). Cellular automaton models and traffic
  flow. J. Phys. A 26, L679.
* Schadschneider, A. (1999). The Nagel–Schreckenberg model revisited. Eur. Phys. J. B 10,
  573–582.
* Zhou, Y., Chen, S. (2014), J. Struct. Eng. (two-lane, two-direction automaton with
  approach roadways and a periodic boundary; 20/30/50 % heavy trucks / light trucks /
  cars).
* Li, Ma, Zhang, Wu (2018), J. Aerosp. Eng. 31(4) (TVDUM), step 6.
"""

from __future__ import annotations

import copy
import json
import math
from dataclasses import dataclass, field
from typing import cast

import numba
import numpy as np
import pandas as pd

from bridgevbi._jit import JIT as _JIT
from bridgevbi.config.schema import load_schema, validate_against_schema
from bridgevbi.errors import ScenarioError

#: Steps whose uniforms are drawn at once (memory (block, kinds, vehicles) doubles).
_BLOCK = 4096


# ---------------------------------------------------------------------------------------
# Compiled kernel
# ---------------------------------------------------------------------------------------


@numba.njit(**_JIT)
def _gap_ahead(occ, lane, front, n_cells, cap):
    """Empty cells ahead of ``front`` in ``lane`` up to ``cap`` (``cap`` if at least that)."""
    c = front + 1
    for g in range(cap):
        if c >= n_cells:
            c -= n_cells
        if occ[lane, c] >= 0:
            return g
        c += 1
    return cap


@numba.njit(**_JIT)
def _gap_behind(occ, lane, rear, n_cells, cap):
    """Empty cells behind ``rear`` in ``lane`` up to ``cap``."""
    c = rear - 1
    for g in range(cap):
        if c < 0:
            c += n_cells
        if occ[lane, c] >= 0:
            return g
        c -= 1
    return cap


@numba.njit(**_JIT)
def _cells_free(occ, lane, front, length, n_cells):
    c = front
    for _ in range(length):
        if c < 0:
            c += n_cells
        if occ[lane, c] >= 0:
            return False
        c -= 1
    return True


@numba.njit(**_JIT)
def _paint(occ, lane, front, length, n_cells, value, stats):
    """Write ``value`` into the vehicle's cells; count writes onto occupied cells."""
    c = front
    for _ in range(length):
        if c < 0:
            c += n_cells
        if value >= 0 and occ[lane, c] >= 0:
            stats[0] += 1  # a collision: must never happen (tests check 0)
        occ[lane, c] = value
        c -= 1


@numba.njit(**_JIT)
def _advance(
    cell,
    lane,
    vel,
    ncell,
    vmax,
    unwr,
    occ,
    vmax_road,
    p_brake,
    p_change,
    uni,
    rec_unwr,
    rec_lane,
    rec_vel,
    record,
    stats,
    lane_changes,
    target,
    claim,
):
    """Advance ``uni.shape[0]`` steps in place.

    stats[0]: cell writes onto occupied cells (collisions), stats[1]: sum of all speeds
    [cells], stats[2]: steps done.  lane_changes[a, b]: changes from lane a to lane b.
    """
    n = cell.size
    n_lanes, n_cells = occ.shape
    cap_ahead = vmax_road + 2  # enough to decide g < v+1 and g_o > v+1
    newv = np.empty(n, np.int64)
    clash = np.zeros(n, np.bool_)
    for s in range(uni.shape[0]):
        # ---- 1. lane-change sub-step (decisions from the state at the start) ----------
        if n_lanes > 1 and p_change > 0.0:
            n_move = 0
            for i in range(n):
                target[i] = -1
                li = lane[i]
                want = vel[i] + 1
                if _gap_ahead(occ, li, cell[i], n_cells, cap_ahead) >= want:
                    continue
                if uni[s, 1, i] >= p_change:
                    continue
                best = -1
                best_gap = -1
                for side in range(2):
                    o = li - 1 if side == 0 else li + 1
                    if o < 0 or o >= n_lanes:
                        continue
                    if not _cells_free(occ, o, cell[i], ncell[i], n_cells):
                        continue
                    go = _gap_ahead(occ, o, cell[i], n_cells, cap_ahead)
                    if go <= want:
                        continue
                    gb = _gap_behind(occ, o, cell[i] - ncell[i] + 1, n_cells, vmax_road + 1)
                    if gb <= vmax_road:
                        continue
                    # both sides possible only with >= 3 lanes, where uni has a third row
                    if go > best_gap or (go == best_gap and uni[s, 2, i] < 0.5):
                        best = o
                        best_gap = go
                if best >= 0:
                    target[i] = best
                    n_move += 1
            if n_move > 0:
                if n_lanes > 2:
                    # entries into one lane from both sides with overlapping cells: both stay
                    for i in range(n):
                        if target[i] >= 0:
                            bit = 1 if target[i] > lane[i] else 2
                            c = cell[i]
                            for _ in range(ncell[i]):
                                if c < 0:
                                    c += n_cells
                                claim[target[i], c] |= bit
                                c -= 1
                    for i in range(n):
                        clash[i] = False
                        if target[i] >= 0:
                            c = cell[i]
                            for _ in range(ncell[i]):
                                if c < 0:
                                    c += n_cells
                                if claim[target[i], c] == 3:
                                    clash[i] = True
                                c -= 1
                    for i in range(n):
                        if target[i] >= 0:
                            c = cell[i]
                            for _ in range(ncell[i]):
                                if c < 0:
                                    c += n_cells
                                claim[target[i], c] = 0
                                c -= 1
                            if clash[i]:
                                target[i] = -1
                for i in range(n):
                    if target[i] >= 0:
                        _paint(occ, lane[i], cell[i], ncell[i], n_cells, -1, stats)
                for i in range(n):
                    if target[i] >= 0:
                        lane_changes[lane[i], target[i]] += 1
                        lane[i] = target[i]
                        _paint(occ, lane[i], cell[i], ncell[i], n_cells, i, stats)
        # ---- 2. Nagel–Schreckenberg update (speeds from the state after the changes) --
        for i in range(n):
            v = vel[i] + 1
            if v > vmax[i]:
                v = vmax[i]
            g = _gap_ahead(occ, lane[i], cell[i], n_cells, v)
            if g < v:
                v = g
            if v > 0 and uni[s, 0, i] < p_brake:
                v -= 1
            newv[i] = v
        for i in range(n):
            if newv[i] > 0:
                _paint(occ, lane[i], cell[i], ncell[i], n_cells, -1, stats)
        total = 0
        for i in range(n):
            v = newv[i]
            vel[i] = v
            total += v
            if v > 0:
                c = cell[i] + v
                if c >= n_cells:
                    c -= n_cells
                cell[i] = c
                unwr[i] += v
                _paint(occ, lane[i], c, ncell[i], n_cells, i, stats)
        stats[1] += total
        stats[2] += 1
        if record:
            for i in range(n):
                rec_unwr[s, i] = unwr[i]
                rec_lane[s, i] = lane[i]
                rec_vel[s, i] = vel[i]


# ---------------------------------------------------------------------------------------
# Ring state and runs
# ---------------------------------------------------------------------------------------


@dataclass
class RingState:
    """One direction's road: every vehicle's front cell, lane, speed, size and vmax.

    Attributes
    ----------
    cell : ndarray of int (V,)
        Front cell of each vehicle, 0 … n_cells-1.
    lane : ndarray of int (V,)
        Lane, 0 … n_lanes-1.
    speed : ndarray of int (V,)
        Speed [cells/step].
    cells : ndarray of int (V,)
        Cells each vehicle occupies (its front cell and ``cells - 1`` behind it).
    vmax : ndarray of int (V,)
        Maximum speed [cells/step].
    n_cells : int
        Cells per lane (ring length).
    n_lanes : int
        Lanes.
    """

    cell: np.ndarray
    lane: np.ndarray
    speed: np.ndarray
    cells: np.ndarray
    vmax: np.ndarray
    n_cells: int
    n_lanes: int

    def __post_init__(self):
        for name in ("cell", "lane", "speed", "cells", "vmax"):
            setattr(self, name, np.array(getattr(self, name), dtype=np.int64).ravel())
        n = self.cell.size
        if any(getattr(self, k).size != n for k in ("lane", "speed", "cells", "vmax")):
            raise ScenarioError("ring", "cell, lane, speed, cells and vmax need one entry per vehicle")
        if n and (self.cell.min() < 0 or self.cell.max() >= self.n_cells):
            raise ScenarioError("ring.cell", f"expected cells in 0 … {self.n_cells - 1}")
        if n and (self.lane.min() < 0 or self.lane.max() >= self.n_lanes):
            raise ScenarioError("ring.lane", f"expected lanes in 0 … {self.n_lanes - 1}")
        if n and (self.cells.min() < 1 or self.vmax.min() < 1 or self.speed.min() < 0):
            raise ScenarioError("ring", "cells and vmax must be >= 1 and speeds >= 0")

    def copy(self) -> RingState:
        return RingState(
            self.cell.copy(),
            self.lane.copy(),
            self.speed.copy(),
            self.cells.copy(),
            self.vmax.copy(),
            self.n_cells,
            self.n_lanes,
        )

    def occupancy(self) -> np.ndarray:
        """Grid (n_lanes, n_cells) of the vehicle index in each cell, -1 where empty.

        Raises
        ------
        ScenarioError
            If two vehicles share a cell.
        """
        occ = np.full((self.n_lanes, self.n_cells), -1, dtype=np.int64)
        count = np.zeros((self.n_lanes, self.n_cells), dtype=np.int64)
        for k in range(int(self.cells.max(initial=0))):
            has = self.cells > k
            c = (self.cell[has] - k) % self.n_cells
            np.add.at(count, (self.lane[has], c), 1)
            occ[self.lane[has], c] = np.nonzero(has)[0]
        if count.max(initial=0) > 1:
            lane, c = np.argwhere(count > 1)[0]
            raise ScenarioError("ring", f"vehicles overlap in lane {lane}, cell {c}")
        return occ


@dataclass
class RingRun:
    """Result of :func:`run_ring`.

    Attributes
    ----------
    unwrapped : ndarray of int (steps+1, V) or None
        Unwrapped front cell (initial cell plus all cells moved since) at every recorded
        state, the initial state first.
    lane, speed : ndarray of int (steps+1, V) or None
        Lane and speed [cells/step] at every recorded state.
    state : RingState
        The final state.
    speed_sum : int
        Sum of the speeds of all vehicles over all steps [cells] (the flow numerator).
    steps : int
        Steps run.
    lane_changes : ndarray of int (n_lanes, n_lanes)
        Number of changes from lane a (row) to lane b (column).
    collisions : int
        Cell writes onto occupied cells; 0 unless the kernel is wrong.
    """

    unwrapped: np.ndarray | None
    lane: np.ndarray | None
    speed: np.ndarray | None
    state: RingState
    speed_sum: int
    steps: int
    lane_changes: np.ndarray
    collisions: int = 0
    extra: dict = field(default_factory=dict)


def run_ring(
    state: RingState,
    steps: int,
    braking_probability: float,
    lane_change_probability: float,
    rng: np.random.Generator,
    record: bool = True,
    vmax_road: int | None = None,
) -> RingRun:
    """Advance a ring by ``steps`` automaton steps (the input state is not changed).

    Parameters
    ----------
    state : RingState
        Start state.
    steps : int
        Number of steps.
    braking_probability : float
        Random-braking probability p [-].
    lane_change_probability : float
        Lane-change probability p_change [-].
    rng : numpy.random.Generator
        Source of all random numbers: per step, one uniform per vehicle for the braking,
        with several lanes one for the lane change and with three or more lanes one for
        ties between the two sides.
    record : bool
        Keep the state after every step (memory 3 × 8 × (steps+1) × V bytes).
    vmax_road : int, optional
        l_o,back of the lane-change safety rule [cells]; default the largest vmax.

    Returns
    -------
    RingRun
    """
    st = state.copy()
    n = st.cell.size
    occ = st.occupancy()
    steps = int(steps)
    if vmax_road is None:
        vmax_road = int(st.vmax.max(initial=1))
    kinds = 1 + (st.n_lanes > 1) + (st.n_lanes > 2)
    stats = np.zeros(3, dtype=np.int64)
    lane_changes = np.zeros((st.n_lanes, st.n_lanes), dtype=np.int64)
    unwr = st.cell.copy()
    target = np.full(n, -1, dtype=np.int64)
    claim = np.zeros((st.n_lanes, st.n_cells) if st.n_lanes > 2 else (1, 1), dtype=np.int8)
    if record:
        rec_u = np.empty((steps + 1, n), dtype=np.int64)
        rec_l = np.empty((steps + 1, n), dtype=np.int64)
        rec_v = np.empty((steps + 1, n), dtype=np.int64)
        rec_u[0], rec_l[0], rec_v[0] = unwr, st.lane, st.speed
    dummy = np.empty((1, 1), dtype=np.int64)
    done = 0
    while done < steps:
        m = min(_BLOCK, steps - done)
        uni = rng.random((m, kinds, n))
        if record:
            ru, rl, rv = (
                rec_u[done + 1 : done + 1 + m],
                rec_l[done + 1 : done + 1 + m],
                rec_v[done + 1 : done + 1 + m],
            )
        else:
            ru = rl = rv = dummy
        _advance(
            st.cell,
            st.lane,
            st.speed,
            st.cells,
            st.vmax,
            unwr,
            occ,
            int(vmax_road),
            float(braking_probability),
            float(lane_change_probability),
            uni,
            ru,
            rl,
            rv,
            bool(record),
            stats,
            lane_changes,
            target,
            claim,
        )
        done += m
    return RingRun(
        rec_u if record else None,
        rec_l if record else None,
        rec_v if record else None,
        st,
        int(stats[1]),
        steps,
        lane_changes,
        int(stats[0]),
    )


def random_ring(n_cells: int, n_lanes: int, cells, vmax, rng: np.random.Generator) -> RingState:
    """Place vehicles uniformly at random, without overlap, at speed 0.

    Parameters
    ----------
    n_cells, n_lanes : int
        Ring length [cells] and lanes.
    cells, vmax : sequence of sequences of int
        Per lane, the footprint [cells] and maximum speed [cells/step] of its vehicles in
        their order along the lane.
    rng : numpy.random.Generator

    Notes
    -----
    In a lane with V vehicles of footprints n_k and F = n_cells − Σ n_k free cells, the V
    gaps are a uniformly random composition of F: V distinct slots among F + V are drawn,
    vehicle k's rear goes to slot_k + Σ_{j<k}(n_j − 1), and the lane is rotated by a random
    offset.
    """
    out_cell, out_lane, out_cells, out_vmax = [], [], [], []
    for lane_index, (lc, lv) in enumerate(zip(cells, vmax)):
        lc = np.asarray(lc, dtype=np.int64)
        lv = np.asarray(lv, dtype=np.int64)
        v = lc.size
        if v == 0:
            continue
        free = n_cells - int(lc.sum())
        if free < 0:
            raise ScenarioError(
                "density",
                f"{v} vehicles taking {int(lc.sum())} cells do not fit in a lane of {n_cells} cells",
            )
        slots = np.sort(rng.choice(free + v, size=v, replace=False))
        rear = slots + np.concatenate([[0], np.cumsum(lc[:-1] - 1)])
        front = (rear + lc - 1 + rng.integers(n_cells)) % n_cells
        out_cell.append(front)
        out_lane.append(np.full(v, lane_index))
        out_cells.append(lc)
        out_vmax.append(lv)

    def cat(parts):
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)

    return RingState(
        cat(out_cell),
        cat(out_lane),
        np.zeros(sum(map(len, out_cell)), np.int64),
        cat(out_cells),
        cat(out_vmax),
        int(n_cells),
        int(n_lanes),
    )


# ---------------------------------------------------------------------------------------
# Configured traffic
# ---------------------------------------------------------------------------------------


def automaton_config(config: dict | None = None) -> dict:
    """The configuration checked against ``automaton.schema.json``, with defaults filled in.

    Raises
    ------
    ScenarioError
        Naming the key (``automaton.<key>``) and the expected form.
    """
    if config is None:
        config = {}
    if not isinstance(config, dict):
        raise ScenarioError("automaton", "expected a mapping of automaton settings")
    schema = load_schema("automaton")
    validate_against_schema(config, schema, root="automaton")
    cfg = copy.deepcopy(config)
    for key, spec in schema["properties"].items():
        if key not in cfg and "default" in spec:
            cfg[key] = copy.deepcopy(spec["default"])
    if "vehicles_per_lane" in config and "density" in config:
        raise ScenarioError(
            "automaton.vehicles_per_lane", "give either density or vehicles_per_lane, not both"
        )
    shares = np.array([c["share"] for c in cfg["classes"].values()], dtype=float)
    if shares.sum() <= 0:
        raise ScenarioError("automaton.classes", "expected at least one class with share > 0")
    n_cells = round(cfg["road_length"] / cfg["cell_length"])
    if n_cells < 2:
        raise ScenarioError("automaton.road_length", "expected at least two cells of cell_length [m]")
    for _name, c in cfg["classes"].items():
        c.setdefault("cells", max(1, math.ceil(c["length"] / cfg["cell_length"] - 1e-9)))
    return cfg


def class_counts(shares, total: int) -> np.ndarray:
    """Integer counts summing to ``total`` in proportion to ``shares`` (largest remainder)."""
    shares = np.asarray(shares, dtype=float)
    exact = shares / shares.sum() * total
    counts = np.floor(exact).astype(np.int64)
    rest = total - counts.sum()
    order = np.argsort(-(exact - counts), kind="stable")
    counts[order[:rest]] += 1
    return counts


@dataclass
class AutomatonResult:
    """Output of :func:`simulate_automaton`.

    Attributes
    ----------
    trajectories : pandas.DataFrame
        One row per vehicle and recorded time (columns in the module docstring), ordered by
        vehicle then time.  ``attrs`` hold ``road_length`` [m] (ring length, a whole number
        of cells), ``cell_length`` [m], ``time_step`` [s], ``lanes``, ``class_cells``,
        ``class_length`` [m] and the configuration (``config``, JSON).
    lane_changes : dict
        Per direction, the (lanes, lanes) array of lane changes a → b over the recorded
        steps.
    flow : dict
        Per direction, the flow over the recorded steps [veh/cell/step per lane].
    collisions : int
        Cell writes onto occupied cells during the run (always 0).
    config : dict
        The validated configuration with defaults.
    """

    trajectories: pd.DataFrame
    lane_changes: dict
    flow: dict
    collisions: int
    config: dict


def simulate_automaton(config: dict | None = None) -> AutomatonResult:
    """Run the cellular automaton of ``config`` (see ``automaton.schema.json``).

    Parameters
    ----------
    config : dict, optional
        Automaton settings; missing keys take their schema defaults.

    Returns
    -------
    AutomatonResult
        ``.trajectories`` is the table of positions and speeds.
    """
    cfg = automaton_config(config)
    dx, dt = float(cfg["cell_length"]), float(cfg["time_step"])
    n_cells = round(cfg["road_length"] / dx)
    n_lanes = int(cfg["lanes"])
    names = list(cfg["classes"])
    shares = [cfg["classes"][k]["share"] for k in names]
    k_cells = np.array([cfg["classes"][k]["cells"] for k in names], dtype=np.int64)
    k_vmax = np.array([cfg["classes"][k]["vmax"] for k in names], dtype=np.int64)
    if "vehicles_per_lane" in cfg:
        per_lane = int(cfg["vehicles_per_lane"])
    else:
        per_lane = round(cfg["density"] * n_cells * dx / 1000.0)
        if per_lane < 1:
            raise ScenarioError(
                "automaton.density",
                f"{cfg['density']} veh/km/lane gives no vehicle on a ring of {n_cells * dx} m",
            )
    children = np.random.SeedSequence(cfg["seed"]).spawn(2)
    frames, lane_changes, flows, collisions = [], {}, {}, 0
    next_id = 0
    vmax_road = int(k_vmax.max())
    for direction in cfg["directions"]:
        rng = np.random.default_rng(children[0 if direction == 1 else 1])
        klass: np.ndarray = np.repeat(np.arange(len(names)), class_counts(shares, per_lane * n_lanes))
        rng.shuffle(klass)
        klass = klass.reshape(n_lanes, per_lane)
        if (k_cells[klass].sum(axis=1) > n_cells).any():
            raise ScenarioError(
                "automaton.density",
                f"{per_lane} vehicles per lane do not fit in {n_cells} cells of {dx} m; lower the density",
            )
        state = random_ring(n_cells, n_lanes, k_cells[klass], k_vmax[klass], rng)
        vclass = klass.ravel()
        warm = run_ring(
            state,
            cfg["warmup_steps"],
            cfg["braking_probability"],
            cfg["lane_change_probability"],
            rng,
            record=False,
            vmax_road=vmax_road,
        )
        run = run_ring(
            warm.state,
            cfg["steps"],
            cfg["braking_probability"],
            cfg["lane_change_probability"],
            rng,
            record=True,
            vmax_road=vmax_road,
        )
        collisions += warm.collisions + run.collisions
        lane_changes[direction] = run.lane_changes
        flows[direction] = run.speed_sum / (n_cells * n_lanes * run.steps)
        frames.append(_frame(run, direction, next_id, vclass, names, dx, dt))
        next_id += state.cell.size
    df = pd.concat(frames, ignore_index=True)
    df["class"] = pd.Categorical.from_codes(df.pop("_class").to_numpy(), categories=names)
    df.attrs.update(
        road_length=n_cells * dx,
        cell_length=dx,
        time_step=dt,
        lanes=n_lanes,
        class_cells={k: int(c) for k, c in zip(names, k_cells)},
        class_length={k: float(cfg["classes"][k]["length"]) for k in names},
        config=json.dumps(cfg),
        source="automaton",
    )
    return AutomatonResult(df, lane_changes, flows, collisions, cfg)


def _frame(run: RingRun, direction: int, id0: int, vclass, names, dx, dt) -> pd.DataFrame:
    # the run was recorded (record=True), so its histories are arrays
    unwrapped = cast(np.ndarray, run.unwrapped)
    lane = cast(np.ndarray, run.lane)
    speed = cast(np.ndarray, run.speed)
    n_t, n = unwrapped.shape
    # vehicle-major order: each vehicle's history is contiguous
    unwr = unwrapped.T.ravel()
    return pd.DataFrame(
        {
            "time_s": np.tile(np.arange(n_t, dtype=np.float64) * dt, n),
            "vehicle_id": np.repeat(np.arange(id0, id0 + n, dtype=np.int64), n_t),
            "direction": np.full(n_t * n, direction, dtype=np.int8),
            "lane": lane.T.ravel().astype(np.int16),
            "position_m": (unwr + 1).astype(np.float64) * dx,
            "cell": (unwr % run.state.n_cells).astype(np.int32),
            "speed_mps": speed.T.ravel().astype(np.float64) * (dx / dt),
            "_class": np.repeat(np.asarray(vclass, dtype=np.int16), n_t),
        }
    )


def automaton_trajectories(config: dict | None = None) -> pd.DataFrame:
    """Shortcut for ``simulate_automaton(config).trajectories``."""
    return simulate_automaton(config).trajectories


# ---------------------------------------------------------------------------------------
# Fundamental diagram
# ---------------------------------------------------------------------------------------


def fundamental_diagram(
    vmax: int,
    p: float,
    densities,
    length_cells: int,
    steps: int,
    warmup: int,
    seed: int,
    lanes: int = 1,
    lane_change_probability: float = 1.0,
) -> np.ndarray:
    """Flow of single-cell vehicles on a ring against density.

    Parameters
    ----------
    vmax : int
        Maximum speed [cells/step].
    p : float
        Random-braking probability [-].
    densities : sequence of float
        Densities ρ [vehicles/cell]; each run places round(ρ · length_cells) vehicles per
        lane, so the density actually simulated is that number divided by length_cells.
    length_cells : int
        Ring length [cells].
    steps, warmup : int
        Steps measured, after ``warmup`` steps from a random start at speed 0.
    seed : int
        Seed; density k uses child k of ``SeedSequence(seed)``.
    lanes : int
        Lanes (with symmetric lane changing between them).
    lane_change_probability : float
        p_change when ``lanes`` > 1.

    Returns
    -------
    ndarray
        Flow J = Σ v / (length_cells · lanes · steps) [vehicles/cell/step per lane], one per
        density.
    """
    densities = np.atleast_1d(np.asarray(densities, dtype=float))
    children = np.random.SeedSequence(seed).spawn(densities.size)
    flow = np.empty(densities.size)
    for k, (rho, child) in enumerate(zip(densities, children)):
        rng = np.random.default_rng(child)
        n = round(rho * length_cells)
        per_lane = [np.ones(n, dtype=np.int64)] * lanes
        state = random_ring(length_cells, lanes, per_lane, [np.full(n, vmax)] * lanes, rng)
        warm = run_ring(state, warmup, p, lane_change_probability, rng, record=False)
        run = run_ring(warm.state, steps, p, lane_change_probability, rng, record=False)
        flow[k] = run.speed_sum / (length_cells * lanes * steps)
    return flow
