"""Vehicle models: planar multi-body spring–damper systems in physical coordinates.

A vehicle is a set of rigid bodies (bounce z and pitch θ each, θ positive nose-up) and
axles (hop z each), joined by linear suspension springs and dampers, standing on the road
through linear tyre springs and dampers at its contact points.  All displacements are
upward and measured from the static equilibrium on a flat rigid road, so gravity appears
only through the static contact forces W_c.  The equations of motion (Lagrange; TVDUM
paper eq. 1) are

    M z̈ + C ż + K z = Aᵀ [k_t ⊙ u + c_t ⊙ u̇]                                   (1)

where u_c is the upward displacement of the ground under contact c (road elevation plus
deck deflection), A maps the vehicle DOFs to the lower end of each tyre spring, and K, C
already contain the tyre terms Aᵀ diag(k_t) A and Aᵀ diag(c_t) A.  The contact force,
compression positive, is

    P_c = W_c − k_t,c (A z − u)_c − c_t,c (A ż − u̇)_c                            (2)

A wheel loses contact when P_c ≤ 0; the linear model keeps the spring attached and the
solver reports such steps instead of hiding them.

Coordinates along the vehicle: x is measured forward from the front axle, so axles and the
kingpin have x ≤ 0.  On the deck a contact sits at ``x_front + direction × offset``.

Models are assembled by :mod:`bridgevbi.vehicles.assembly` and built by name in
:mod:`bridgevbi.vehicles.builders`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

GRAVITY = 9.81
"""Acceleration of gravity g [m/s²]."""


@dataclass(frozen=True)
class VehicleModel:
    """Linear vehicle model ready for the solver.

    Attributes
    ----------
    name : str
        Model or database id.
    dof_labels : tuple of str
        One label per DOF, e.g. ``("body_bounce", "body_pitch", "axle_1", "axle_2")``.
        Bounce and hop DOFs are [m] upward, pitch [rad] nose-up.
    mass, damping, stiffness : ndarray (n_dof, n_dof)
        [kg, kg m²], [N s/m], [N/m]; include the tyres (contact springs to the ground).
    contact_offset : ndarray (n_contacts,)
        Position of each tyre contact relative to the front axle [m], ≤ 0 (behind).
    contact_attachment : ndarray (n_contacts, n_dof)
        Row c gives the displacement of the lower end of tyre c from the DOFs (A in eq. 1).
    contact_stiffness, contact_damping : ndarray (n_contacts,)
        Tyre (or, for a massless wheel, suspension) stiffness [N/m] and damping [N s/m].
    static_contact_force : ndarray (n_contacts,)
        W_c [N], compression positive.
    contact_lateral : ndarray (n_contacts,) or None
        Lateral position of each tyre contact [m] in the vehicle's axes (y to the
        vehicle's left of its centre line); None for a planar model (every contact on the
        centre line).  A spatial model (:mod:`bridgevbi.vehicles.spatial`) has one per wheel.
    leaf_connectivity : ndarray (n_leaves, n_dof) or None
        Row e gives the extension δ_e = row · z of a multi-leaf spring (the suspension
        element of an axle or wheel with interleaf friction, :mod:`bridgevbi.vehicles.leaf_spring`);
        None: no leaf springs.
    leaf_friction_force, leaf_beta : ndarray (n_leaves,) or None
        Each leaf spring's friction force F_f [N] (half the band) and β [m].
    contact_axis : ndarray (n_contacts,) int or None
        0 for a vertical contact (a tyre on the road), 1 for a lateral one (a tyre's lateral
        spring on the deck's lateral displacement, :mod:`bridgevbi.vehicles.spatial` eq. 2),
        whose wheel is vertical contact c − n_vertical (the lateral contacts follow the
        vertical ones in the same order); None: every contact vertical.
    """

    name: str
    dof_labels: tuple[str, ...]
    mass: FloatArray
    damping: FloatArray
    stiffness: FloatArray
    contact_offset: FloatArray
    contact_attachment: FloatArray
    contact_stiffness: FloatArray
    contact_damping: FloatArray
    static_contact_force: FloatArray
    physical_labels: tuple[str, ...] | None = None
    physical_mass: FloatArray | None = None
    transformation: FloatArray | None = None
    contact_lateral: FloatArray | None = None
    leaf_connectivity: FloatArray | None = None
    leaf_friction_force: FloatArray | None = None
    leaf_beta: FloatArray | None = None
    contact_axis: NDArray[np.int64] | None = None

    @property
    def n_vertical_contacts(self) -> int:
        """Number of vertical contacts (the tyres on the road), the first contacts."""
        return self.n_contacts if self.contact_axis is None else int(np.count_nonzero(self.contact_axis == 0))

    @property
    def n_leaves(self) -> int:
        """Number of multi-leaf springs with interleaf friction."""
        return 0 if self.leaf_connectivity is None else int(self.leaf_connectivity.shape[0])

    @property
    def is_spatial(self) -> bool:
        """Whether the model has wheels off its centre line (left and right tyres)."""
        return self.contact_lateral is not None

    @property
    def n_dof(self) -> int:
        return len(self.dof_labels)

    @property
    def n_contacts(self) -> int:
        return int(self.contact_offset.size)

    @property
    def length(self) -> float:
        """Distance from the front to the rear contact [m]."""
        return float(-self.contact_offset.min()) if self.n_contacts else 0.0

    @property
    def gross_weight(self) -> float:
        """Sum of the vertical static contact forces [N]."""
        return float(self.static_contact_force[: self.n_vertical_contacts].sum())

    def without_inert_lateral(self) -> VehicleModel:
        """The model without its lateral DOFs and contacts when nothing couples them to the
        vertical ones (lateral springs at the roll axes: M, C and K block-diagonal between
        the two sets): on a deck without lateral modes and without lateral loads they never
        move, and leaving them out halves the contacts.  Else, or without lateral DOFs, the
        model itself."""
        if self.contact_axis is None:
            return self
        lateral = np.array([label.endswith(("_lateral", "_yaw")) for label in self.dof_labels])
        v, lat = ~lateral, lateral
        for matrix in (self.mass, self.damping, self.stiffness):
            if np.any(matrix[np.ix_(v, lat)] != 0.0):
                return self
        nv = self.n_vertical_contacts
        if np.any(self.contact_attachment[:nv][:, lat] != 0.0):
            return self
        T = self.transformation
        keep_phys = None
        if self.physical_labels is not None and T is not None:
            keep_phys = np.array([not label.endswith(("_lateral", "_yaw")) for label in self.physical_labels])
        return VehicleModel(
            name=self.name,
            dof_labels=tuple(label for label, keep in zip(self.dof_labels, v) if keep),
            mass=self.mass[np.ix_(v, v)],
            damping=self.damping[np.ix_(v, v)],
            stiffness=self.stiffness[np.ix_(v, v)],
            contact_offset=self.contact_offset[:nv],
            contact_attachment=self.contact_attachment[:nv][:, v],
            contact_stiffness=self.contact_stiffness[:nv],
            contact_damping=self.contact_damping[:nv],
            static_contact_force=self.static_contact_force[:nv],
            physical_labels=None
            if keep_phys is None or self.physical_labels is None
            else tuple(label for label, keep in zip(self.physical_labels, keep_phys) if keep),
            physical_mass=None
            if keep_phys is None or self.physical_mass is None
            else self.physical_mass[keep_phys],
            transformation=None if keep_phys is None or T is None else T[np.ix_(keep_phys, v)],
            contact_lateral=None if self.contact_lateral is None else self.contact_lateral[:nv],
            leaf_connectivity=None if self.leaf_connectivity is None else self.leaf_connectivity[:, v],
            leaf_friction_force=self.leaf_friction_force,
            leaf_beta=self.leaf_beta,
        )

    def natural_frequencies(self) -> tuple[FloatArray, FloatArray]:
        """Undamped natural frequencies [Hz] on a rigid road, with mode shapes.

        Returns
        -------
        frequency : ndarray (n_dof,)
        modes : ndarray (n_dof, n_dof), columns mass-normalised
        """
        if self.n_dof == 0:
            return np.zeros(0), np.zeros((0, 0))
        w2, vec = scipy.linalg.eigh(self.stiffness, self.mass)
        return np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi), vec


def characteristic_frequencies(model: VehicleModel) -> dict[str, list[Any]]:
    """Body-bounce, body-pitch and axle-hop frequencies of a vehicle [Hz].

    Each mode is assigned to the DOF that holds the largest share of its kinetic energy
    (m_j φ_j² in the physical coordinates, where the mass matrix is diagonal, so that the
    trailer's bounce, eliminated by the fifth-wheel constraint, counts as bounce), summed by
    kind: body bounce, body pitch, axle hop (the usual naming of truck modes, Cebon 1999,
    ch. 3).

    Returns
    -------
    dict
        ``{"bounce": [...], "pitch": [...], "axle_hop": [...], "roll": [...], "lateral": [...],
        "yaw": [...], "modes": [(f, kind), ...]}``
    """
    freq, vec = model.natural_frequencies()
    kinds_all = ("bounce", "pitch", "axle_hop", "roll", "lateral", "yaw")
    out: dict[str, list[Any]] = {k: [] for k in kinds_all}
    out["modes"] = []
    labels: tuple[str, ...] | None
    if model.physical_mass is not None:
        labels, mass, T = model.physical_labels, model.physical_mass, model.transformation
        # the assembly sets the three physical-coordinate fields together
        assert labels is not None and T is not None
    else:
        labels, mass, T = model.dof_labels, np.diag(model.mass), np.eye(model.n_dof)

    def kind(label: str) -> str:
        if label.endswith("_lateral"):
            return "lateral"
        if label.endswith("_yaw"):
            return "yaw"
        if "roll" in label:
            return "roll"
        if "bogie" in label:  # a bogie's hop and pitch: its axles hopping together or in turn
            return "axle_hop"
        if "pitch" in label:
            return "pitch"
        if "axle" in label or "hop" in label:
            return "axle_hop"
        return "bounce"

    kinds = np.array([kind(lab) for lab in labels])
    for f, phi in zip(freq, vec.T):
        energy = mass * (T @ phi) ** 2
        share = {k: energy[kinds == k].sum() for k in kinds_all}
        k = max(share, key=share.__getitem__)
        out["modes"].append((float(f), k))
        out[k].append(float(f))
    return out


def as_moving_forces(model: VehicleModel) -> VehicleModel:
    """The same axles as constant forces W_c (the ``moving_force`` solver method): the
    vertical contacts alone, a lateral tyre's force being no load without the vehicle."""
    n = model.n_vertical_contacts
    return VehicleModel(
        name=model.name,
        dof_labels=(),
        mass=np.zeros((0, 0)),
        damping=np.zeros((0, 0)),
        stiffness=np.zeros((0, 0)),
        contact_offset=model.contact_offset[:n],
        contact_attachment=np.zeros((n, 0)),
        contact_stiffness=np.zeros(n),
        contact_damping=np.zeros(n),
        static_contact_force=model.static_contact_force[:n],
        contact_lateral=None if model.contact_lateral is None else model.contact_lateral[:n],
    )
