"""Assembly of a spatial vehicle model: bodies that bounce, pitch and roll on axles that hop
and roll, with a left and a right wheel per axle.

The vehicle's axes: x forward (from the front axle, axles at x ≤ 0), y to the vehicle's
left, z up.  Pitch θ is positive nose-up and roll φ positive counter-clockwise about +x,
so that a point (x, y) of body b moves up by

    z_b + (x − x_b) θ_b + y φ_b                                                   (1)

and a point at y on axle a by z_a + y φ_a.  Each side s = ±1 (left, right) of an axle has
a suspension spring–damper between the body at (x_a, s d_a/2) and the axle at s d_a/2, and
a tyre spring–damper between the axle at s b_a/2 and the road; d_a is the suspension's
lateral spacing (by default the track width b_a).  The energies ½ k δ² of the springs give
K and C exactly as the planar assembly (:mod:`bridgevbi.vehicles.assembly`) does, and the
contact attachment A (row c: the displacement of the lower end of tyre c) with the same
equations of motion and contact force (:mod:`bridgevbi.vehicles.model`, eq. 1–2).

These are the vertical DOFs of the spatial vehicles of the source papers: 3 + 2 n_axles
(an axle's hop and roll are its two wheels' vertical motions, as in Nassif & Liu 2004's
vertical-and-twist axle sets).

Lateral DOFs (when every side has a lateral tyre stiffness): each body's lateral
displacement Y_b and each wheel's Y_{a,s}, positive to the vehicle's left, as TVDUM's
4 n_z + 4 DOFs of a body (Li et al. 2018: body bounce, pitch, lateral and roll, each wheel
vertical and lateral; no yaw) and Zhou & Chen's (2014) 8 lateral DOFs of their 19-DOF
tractor–trailer (no yaw either).  On each side of each axle an upper lateral spring–damper
joins the body, at the height h above its roll axis where the springs act, to the wheel,

    δ_upper = Y_b + (x_a − x_b) ψ_b − h φ_b − Y_{a,s}                             (2)

(a point at height h of a body rolling by φ moves by −h φ laterally; yawing by ψ,
counter-clockwise seen from above, a point x_a − x_b ahead of the centre of mass moves by
(x_a − x_b) ψ: the optional yaw DOF, which neither paper has), and a lower one, the
tyre's lateral stiffness, joins the wheel to the deck: a *lateral contact*
(``contact_axis`` 1), P = W + k (v − Y_{a,s}) + c (v̇ − Ẏ_{a,s}), v the deck's lateral
displacement under the wheel in the vehicle's axes (the deck's −v for a vehicle towards
−x), positive when the deck pulls the wheel to the vehicle's left; the deck gets −P.  It is
the vertical contact law (:mod:`bridgevbi.vehicles.model`, eq. 2) with no road, on the
deck's lateral mode shapes, its preload W the tyre's force at the static equilibrium (zero
for equal sides or given axle loads), and it carries no force while its wheel is in the
air.  With h = 0 (the papers give no heights) the lateral DOFs are not coupled to the
vertical ones, and only the deck's lateral motion or loads acting laterally (wind,
earthquake) move them; with h ≠ 0 roll drives them.  The fifth wheel couples the two
bodies vertically only, which keeps Zhou & Chen's count of 19.

Two limits of this linear model, both as in Zhou & Chen: a lateral tyre keeps its full
stiffness whenever its wheel is on the road, whatever its vertical load (no friction limit
μ P); and a body's lateral DOF is its motion at the roll axis with a diagonal mass, so a
centre of mass above the roll axis adds no inertial coupling between roll and lateral.

The planar model is its symmetric limit: with equal sides, on a road whose two wheel
tracks have the same profile and a deck that does not twist, roll is never excited and
bounce, pitch and hop obey the planar equations with the per-axle values (each side
carrying half of the axle's suspension, tyre and load).  Contacts are ordered axle by
axle, left then right; ``contact_lateral`` gives their y [m] in the vehicle's axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from bridgevbi.errors import ScenarioError
from bridgevbi.vehicles.assembly import (
    bogie_mass_matrix,
    bogies,
    kingpin_constraint,
    leaf_springs,
    static_contact_forces,
)
from bridgevbi.vehicles.model import GRAVITY, FloatArray, VehicleModel


@dataclass(frozen=True)
class SpatialBody:
    """A rigid body: mass [kg], pitch and roll inertia about its centre of mass [kg m²],
    and its centre of mass ``x`` [m] forward of the front axle (≤ 0), on the vehicle's
    centre line (y = 0)."""

    mass: float
    pitch_inertia: float
    roll_inertia: float
    x: float
    name: str = "body"
    #: height h [m] above the body's roll axis at which its upper lateral springs act (eq. 2)
    lateral_spring_height: float = 0.0
    #: yaw inertia about the vertical axis through the centre of mass [kg m²]; 0: no yaw DOF
    yaw_inertia: float = 0.0


@dataclass(frozen=True)
class Side:
    """One side of an axle: suspension and tyre stiffness [N/m] and damping [N s/m]."""

    suspension_stiffness: float
    suspension_damping: float
    tyre_stiffness: float
    tyre_damping: float
    #: a multi-leaf spring's friction force F_f [N] and β [m]; 0: a linear spring
    leaf_friction_force: float = 0.0
    leaf_beta: float = 0.0
    #: lateral suspension (upper) and tyre (lower) stiffness [N/m] and damping [N s/m],
    #: eq. (2); a lateral tyre stiffness of 0 on every side: no lateral DOFs
    lateral_suspension_stiffness: float = 0.0
    lateral_suspension_damping: float = 0.0
    lateral_tyre_stiffness: float = 0.0
    lateral_tyre_damping: float = 0.0


@dataclass(frozen=True)
class SpatialAxle:
    """An axle at ``x`` [m] forward of the front axle, hung from ``body``: its mass [kg] and
    roll inertia [kg m²], the track width [m] between its tyre contacts, the lateral
    spacing of its suspension [m] and its ``left`` and ``right`` sides."""

    x: float
    body: int
    mass: float
    roll_inertia: float
    track_width: float
    suspension_spacing: float
    left: Side
    right: Side


def assemble_spatial_vehicle(
    name: str,
    bodies: Sequence[SpatialBody],
    axles: Sequence[SpatialAxle],
    static_axle_loads: npt.ArrayLike | None = None,
    key: str = "parameters",
    kingpin: float | None = None,
    groups: Sequence[Sequence[int]] = (),
) -> VehicleModel:
    """Assemble M, C, K and the contact data of a spatial vehicle.

    Parameters
    ----------
    name : str
        Model id.
    bodies : list of SpatialBody
        One body (rigid truck) or two (tractor, semitrailer).
    axles : list of SpatialAxle
        Front to rear; every axle has a positive mass.
    static_axle_loads : array or None
        Static axle loads [N] (both wheels), realised by the spring preloads and shared
        equally by the two wheels (the centres of mass are on the centre line, so the roll
        moments balance).  None: from the gravity equilibrium of the model on a flat rigid
        road.
    key : str
        The parameters' key, for errors.
    kingpin : float or None
        x [m] of the fifth wheel joining body 0 and body 1 (required with two bodies).  The
        coupling holds the two bodies together vertically at the kingpin and leaves the
        trailer free to roll against the tractor: one constraint, as in the tractor–trailer
        models of Nassif & Liu (2004) and Zhou & Chen (2014); it is eliminated by
        z_phys = T z (the trailer's bounce follows from the pitch of both bodies and the
        tractor's bounce), M = Tᵀ M_phys T, K = Tᵀ K_phys T.
    groups : list of lists of int
        Load-sharing bogies (:mod:`bridgevbi.vehicles.assembly`): adjacent axles (0-based)
        on one rigid walking beam that hops, pitches and rolls (``bogie_<k>``,
        ``bogie_<k>_pitch``, ``bogie_<k>_roll``), hung from the body at its pivot by the
        sum of the group's suspensions on each side, at the group's mean suspension spacing.

    Returns
    -------
    VehicleModel
        DOFs ``<body>_bounce, <body>_pitch, <body>_roll`` per body (the trailer without its
        bounce), ``axle_1, axle_1_roll, …``; contacts axle by axle, left then right, with
        ``contact_lateral`` ±b/2.
    """
    if len(bodies) not in (1, 2):
        raise ValueError("one or two bodies supported")
    labels: list[str] = []
    masses: list[float] = []
    for body in bodies:
        labels += [f"{body.name}_bounce", f"{body.name}_pitch", f"{body.name}_roll"]
        masses += [body.mass, body.pitch_inertia, body.roll_inertia]
    for a in axles:
        if a.mass <= 0:
            raise ScenarioError(f"{key}.axle_masses", "expected positive axle masses [kg]")
    groups, group_of, pivots = bogies(groups, axles, static_axle_loads, key, (1,) if len(bodies) == 2 else ())
    hop: dict[int, int] = {}  # each axle's (or its bogie's) hop DOF; pitch follows a bogie's hop
    for i, a in enumerate(axles):
        g = group_of.get(i)
        if g is None:
            hop[i] = len(labels)
            labels += [f"axle_{i + 1}", f"axle_{i + 1}_roll"]
            masses += [a.mass, a.roll_inertia]
        elif i == groups[g][0]:
            members = groups[g]
            for j in members:
                hop[j] = len(labels)
            labels += [f"bogie_{g + 1}", f"bogie_{g + 1}_pitch", f"bogie_{g + 1}_roll"]
            masses += [
                sum(axles[j].mass for j in members),
                sum(axles[j].mass * (axles[j].x - pivots[g]) ** 2 for j in members),
                sum(axles[j].roll_inertia for j in members),
            ]
    n = len(labels)

    def body_point(b: int, x: float, y: float) -> FloatArray:
        d = np.zeros(n)
        d[3 * b], d[3 * b + 1], d[3 * b + 2] = 1.0, x - bodies[b].x, y  # eq. (1)
        return d

    def axle_point(i: int, y: float, x: float | None = None) -> FloatArray:
        """A point at y on axle i, or at (x, y) on its bogie."""
        d = np.zeros(n)
        g = group_of.get(i)
        if g is None:
            d[hop[i]], d[hop[i] + 1] = 1.0, y
        else:
            d[hop[i]], d[hop[i] + 1], d[hop[i] + 2] = 1.0, (axles[i].x if x is None else x) - pivots[g], y
        return d

    K = np.zeros((n, n))
    C = np.zeros((n, n))
    for g, members in enumerate(groups):
        spacing = float(np.mean([axles[j].suspension_spacing for j in members]))
        for s, which in ((1.0, "left"), (-1.0, "right")):
            y_s = s * spacing / 2
            d = body_point(axles[members[0]].body, pivots[g], y_s) - axle_point(members[0], y_s, pivots[g])
            K += sum(getattr(axles[j], which).suspension_stiffness for j in members) * np.outer(d, d)
            C += sum(getattr(axles[j], which).suspension_damping for j in members) * np.outer(d, d)
    A_rows, kt, ct, lateral, offsets = [], [], [], [], []
    leaf_rows, sides = [], []
    for i, a in enumerate(axles):
        for s, side in ((1.0, a.left), (-1.0, a.right)):
            y_s = s * a.suspension_spacing / 2
            if i not in group_of:
                d = body_point(a.body, a.x, y_s) - axle_point(i, y_s)
                K += side.suspension_stiffness * np.outer(d, d)
                C += side.suspension_damping * np.outer(d, d)
            else:
                d = np.zeros(n)  # the bogie's suspension is the group's, above
            leaf_rows.append(d)
            sides.append(side)
            A_rows.append(axle_point(i, s * a.track_width / 2))
            kt.append(side.tyre_stiffness)
            ct.append(side.tyre_damping)
            lateral.append(s * a.track_width / 2)
            offsets.append(a.x)
    A = np.array(A_rows)
    kc, cc = np.array(kt, float), np.array(ct, float)
    K += A.T @ (kc[:, None] * A)
    C += A.T @ (cc[:, None] * A)
    n_vertical = A.shape[0]
    lateral_dofs = _lateral_dofs(bodies, axles, key)
    if lateral_dofs:
        # the lateral DOFs after the vertical ones, the lateral contacts after the vertical
        # ones: a vehicle's vertical part is numbered as without them
        body_lateral, wheel_lateral = {}, {}
        body_yaw: dict[int, int] = {}
        for b, body in enumerate(bodies):
            body_lateral[b] = len(labels)
            labels.append(f"{body.name}_lateral")
            masses.append(body.mass)
            if body.yaw_inertia > 0:
                body_yaw[b] = len(labels)
                labels.append(f"{body.name}_yaw")
                masses.append(body.yaw_inertia)
        for i, a in enumerate(axles):
            for which in ("left", "right"):
                wheel_lateral[i, which] = len(labels)
                labels.append(f"axle_{i + 1}_{which}_lateral")
                masses.append(a.mass / 2)  # each wheel carries half its axle laterally
        n_all = len(labels)
        K, C = _grow(K, n_all), _grow(C, n_all)
        A = np.hstack([A, np.zeros((A.shape[0], n_all - n))])
        leaf_rows = [np.concatenate([r, np.zeros(n_all - n)]) for r in leaf_rows]
        n = n_all
        rows, k_lat, c_lat = [], [], []
        for i, a in enumerate(axles):
            for s, which in ((1.0, "left"), (-1.0, "right")):
                side = getattr(a, which)
                d = np.zeros(n)  # eq. (2)
                d[body_lateral[a.body]] = 1.0
                if a.body in body_yaw:
                    d[body_yaw[a.body]] = a.x - bodies[a.body].x
                d[3 * a.body + 2] = -bodies[a.body].lateral_spring_height
                d[wheel_lateral[i, which]] -= 1.0
                K += side.lateral_suspension_stiffness * np.outer(d, d)
                C += side.lateral_suspension_damping * np.outer(d, d)
                row = np.zeros(n)
                row[wheel_lateral[i, which]] = 1.0
                rows.append(row)
                k_lat.append(side.lateral_tyre_stiffness)
                c_lat.append(side.lateral_tyre_damping)
                lateral.append(s * a.track_width / 2)
                offsets.append(a.x)
        A_lat = np.array(rows)
        kl, cl = np.array(k_lat, float), np.array(c_lat, float)
        K += A_lat.T @ (kl[:, None] * A_lat)
        C += A_lat.T @ (cl[:, None] * A_lat)
        A = np.vstack([A, A_lat])
        kc, cc = np.concatenate([kc, kl]), np.concatenate([cc, cl])

    if len(bodies) == 2:
        if kingpin is None:
            raise ScenarioError(f"{key}.kingpin_position", "required for a two-body vehicle")
        T, keep = kingpin_constraint(3, body_point(0, kingpin, 0.0), body_point(1, kingpin, 0.0))
    else:
        keep = list(range(n))
        T = np.eye(n)
    m_phys = np.asarray(masses, float)
    M = T.T @ bogie_mass_matrix(m_phys, groups, axles, pivots, [hop[m[0]] for m in groups]) @ T
    K = T.T @ K @ T
    C = T.T @ C @ T
    A = A @ T

    gravity = np.zeros(n)
    for b, body in enumerate(bodies):
        gravity[3 * b] = -GRAVITY * body.mass
    for i, a in enumerate(axles):
        gravity[hop[i]] -= GRAVITY * a.mass
        if i in group_of:  # the axle's weight about its bogie's pivot
            gravity[hop[i] + 1] -= GRAVITY * a.mass * (a.x - pivots[group_of[i]])
    weight = GRAVITY * (sum(b.mass for b in bodies) + sum(a.mass for a in axles))
    W = static_contact_forces(
        K, A[:n_vertical], kc[:n_vertical], T, gravity, static_axle_loads, 2, key, weight
    )
    axis = None
    if lateral_dofs:
        # a lateral tyre's preload: its force at the static equilibrium (none when the
        # preloads realise given axle loads, or when nothing couples roll to the lateral DOFs)
        lat = slice(n_vertical, None)
        W_lat = (
            -kc[lat] * (A[lat] @ np.linalg.solve(K, T.T @ gravity))
            if static_axle_loads is None
            else np.zeros(A.shape[0] - n_vertical)
        ) + 0.0  # no −0.0
        W = np.concatenate([W, W_lat])
        axis = np.concatenate([np.zeros(n_vertical, np.int64), np.ones(A.shape[0] - n_vertical, np.int64)])
    leaf, friction, beta = leaf_springs(
        leaf_rows, [s.leaf_friction_force for s in sides], [s.leaf_beta for s in sides], T
    )
    return VehicleModel(
        name=name,
        dof_labels=tuple(labels[j] for j in keep),
        mass=M,
        damping=C,
        stiffness=K,
        contact_offset=np.asarray(offsets, float),
        contact_attachment=A,
        contact_stiffness=kc,
        contact_damping=cc,
        static_contact_force=W,
        physical_labels=tuple(labels),
        physical_mass=m_phys,
        transformation=T,
        contact_lateral=np.asarray(lateral, float),
        leaf_connectivity=leaf,
        leaf_friction_force=friction,
        leaf_beta=beta,
        contact_axis=axis,
    )


def _lateral_dofs(bodies: Sequence[SpatialBody], axles: Sequence[SpatialAxle], key: str) -> bool:
    """Whether the vehicle has lateral DOFs: every side of every axle a lateral tyre and
    suspension stiffness > 0 (and damping ≥ 0), or none a lateral tyre stiffness."""
    sides = [(i, which, getattr(a, which)) for i, a in enumerate(axles) for which in ("left", "right")]
    given = [sd.lateral_tyre_stiffness > 0 for _, _, sd in sides]
    if not any(given):
        return False
    for i, which, sd in sides:
        for name in ("lateral_tyre_stiffness", "lateral_suspension_stiffness"):
            if not getattr(sd, name) > 0:
                raise ScenarioError(
                    f"{key}.{name}",
                    f"axle {i + 1}, {which} side: expected a positive stiffness [N/m] (a vehicle with "
                    "lateral DOFs needs lateral tyre and suspension springs on every side)",
                )
        for name in ("lateral_tyre_damping", "lateral_suspension_damping"):
            if not getattr(sd, name) >= 0:
                raise ScenarioError(
                    f"{key}.{name}", f"axle {i + 1}, {which} side: expected damping ≥ 0 [N s/m]"
                )
    for b in bodies:
        if not np.isfinite(b.lateral_spring_height):
            raise ScenarioError(f"{key}.lateral_spring_height", "expected a height [m]")
        if not (np.isfinite(b.yaw_inertia) and b.yaw_inertia >= 0):
            raise ScenarioError(f"{key}.yaw_inertia", "expected a yaw inertia ≥ 0 [kg m²]")
    return True


def _grow(matrix: FloatArray, n: int) -> FloatArray:
    """``matrix`` in the top-left corner of an n × n zero matrix."""
    out = np.zeros((n, n))
    out[: matrix.shape[0], : matrix.shape[1]] = matrix
    return out
