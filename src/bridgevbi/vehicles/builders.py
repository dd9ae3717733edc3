"""The built-in vehicle models by name, from the ``parameters`` mapping of a scenario vehicle.

``moving_force`` (constant axle forces, no dynamics), ``sprung_mass`` (one body on one
suspension), ``quarter_car`` (a sprung and an unsprung mass), ``rigid_truck`` (one body on
2+ axles, bounce and pitch) and ``tractor_semitrailer`` (two bodies joined at the
kingpin).  Each builder checks its parameters (SI units: masses [kg], stiffness [N/m],
damping [N s/m], lengths [m]) and assembles the model with
:func:`bridgevbi.vehicles.assembly.assemble_planar_vehicle`; :data:`MODEL_BUILDERS` is the
table a scenario's ``model`` name is looked up in.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from typing import Any, NamedTuple, Protocol

import numpy as np

from bridgevbi.errors import ScenarioError, warn_input
from bridgevbi.validate import check_keys, integer, number_field, numbers
from bridgevbi.vehicles.assembly import Axle, Body, assemble_planar_vehicle
from bridgevbi.vehicles.model import GRAVITY, FloatArray, VehicleModel
from bridgevbi.vehicles.spatial import Side, SpatialAxle, SpatialBody, assemble_spatial_vehicle

#: Units of the builders' parameters by the end of their names, for the messages.
_UNITS = (
    ("mass", "kg"),
    ("masses", "kg"),
    ("stiffness", "N/m"),
    ("damping", "N s/m"),
    ("inertia", "kg m²"),
    ("gyration", "m"),
    ("position", "m"),
    ("load", "N"),
    ("loads", "N"),
    ("spacings", "m"),
    ("offsets", "m"),
    ("force", "N"),
    ("beta", "m"),
)


def _axle_groups(params: Mapping[str, Any], n: int, key: str) -> list[list[int]]:
    """``axle_groups``: lists of adjacent axle numbers (1 = the front axle) that share their
    load through a bogie (:mod:`bridgevbi.vehicles.assembly`), as 0-based indices; none by
    default."""
    groups = params.get("axle_groups") or []
    where = f"{key}.axle_groups"
    if not isinstance(groups, (list, tuple)) or not all(isinstance(g, (list, tuple)) for g in groups):
        raise ScenarioError(
            where, "expected a list of lists of axle numbers, e.g. [[2, 3]] for a rear tandem"
        )
    out = []
    for g in groups:
        if not all(isinstance(i, int) and not isinstance(i, bool) and 1 <= i <= n for i in g):
            raise ScenarioError(where, f"expected axle numbers 1 to {n} (1 = the front axle), got {list(g)}")
        out.append([i - 1 for i in g])
    return out


def _leaf_parameters(params: Mapping[str, Any], n: int, key: str) -> tuple[FloatArray, FloatArray]:
    """``leaf_friction_force`` [N] (the friction band's half width of each axle's multi-leaf
    spring, 0: a linear spring; default none) and ``leaf_beta`` [m] (required with a
    friction force), one value per axle or one for all (:mod:`bridgevbi.vehicles.leaf_spring`)."""
    friction = _per_axle(params, "leaf_friction_force", n, key, default=0.0)
    if not np.any(friction > 0):
        if "leaf_beta" in params:
            raise ScenarioError(
                f"{key}.leaf_beta", "given without a leaf_friction_force: no leaf spring uses it"
            )
        return friction, np.zeros(n)
    beta = _per_axle(params, "leaf_beta", n, key)
    if np.any((friction > 0) & ~(beta > 0)):
        raise ScenarioError(
            f"{key}.leaf_beta", "expected a positive beta [m] for every axle with a leaf_friction_force"
        )
    return friction, beta


def _unit(name: str) -> str | None:
    return next((unit for end, unit in _UNITS if name.endswith(end)), None)


def _number(
    params: Mapping[str, Any], name: str, key: str, allow_zero: bool = False, default: float | None = None
) -> float:
    """``params[name]`` [its unit], positive (non-negative with ``allow_zero``)."""
    return number_field(
        params, name, key, _unit(name), default=default, positive=not allow_zero, nonnegative=allow_zero
    )


def _per_axle(
    params: Mapping[str, Any],
    name: str,
    n: int,
    key: str,
    allow_zero: bool = True,
    default: float | None = None,
) -> FloatArray:
    """``params[name]``: one value per axle (``n``) or one for all, non-negative (positive
    without ``allow_zero``); ``default`` for every axle when absent."""
    if name not in params:
        if default is not None:
            return np.full(n, float(default))
        raise ScenarioError(f"{key}.{name}", f"missing (expected one number per axle, {n})")
    return numbers(
        params[name],
        f"{key}.{name}",
        f"numbers [{_unit(name)}]",
        count=n,
        per="axle",
        positive=not allow_zero,
        nonnegative=allow_zero,
    )


def moving_force(
    params: Mapping[str, Any], key: str = "parameters", name: str = "moving_force"
) -> VehicleModel:
    """A constant force without dynamics: ``{load [N]}`` or ``{axle_loads [N], axle_spacings [m]}``."""
    check_keys(params, {"load", "axle_loads", "axle_spacings"}, key, problem="unknown parameter")
    if "axle_loads" in params:
        loads = numbers(params["axle_loads"], f"{key}.axle_loads", "axle loads [N]", positive=True)
        n = loads.size
        spacings = _per_axle(params, "axle_spacings", n - 1, key) if n > 1 else np.zeros(0)
        offsets = -np.concatenate([[0.0], np.cumsum(spacings)])
    else:
        loads = np.array([_number(params, "load", key)])
        offsets = np.zeros(1)
    n = loads.size
    return VehicleModel(
        name=name,
        dof_labels=(),
        mass=np.zeros((0, 0)),
        damping=np.zeros((0, 0)),
        stiffness=np.zeros((0, 0)),
        contact_offset=offsets,
        contact_attachment=np.zeros((n, 0)),
        contact_stiffness=np.zeros(n),
        contact_damping=np.zeros(n),
        static_contact_force=loads,
    )


def sprung_mass(
    params: Mapping[str, Any], key: str = "parameters", name: str = "sprung_mass"
) -> VehicleModel:
    """A mass on a spring–damper with a massless wheel: ``{mass [kg], stiffness [N/m], damping [N s/m]}``."""
    check_keys(params, {"mass", "stiffness", "damping"}, key, problem="unknown parameter")
    m = _number(params, "mass", key)
    k = _number(params, "stiffness", key)
    c = _number(params, "damping", key, allow_zero=True, default=0.0)
    return assemble_planar_vehicle(name, [Body(m, None, 0.0, "mass")], [Axle(0.0, 0, 0.0, k, c, 0.0, 0.0)])


def quarter_car(
    params: Mapping[str, Any], key: str = "parameters", name: str = "quarter_car"
) -> VehicleModel:
    """Sprung and unsprung mass with suspension and tyre spring–dampers."""
    allowed = {"sprung_mass", "unsprung_mass"} | (set(_AXLE_KEYS) - {"axle_masses"})
    check_keys(params, allowed, key, problem="unknown parameter")
    ms = _number(params, "sprung_mass", key)
    mu = _number(params, "unsprung_mass", key)
    friction, beta = _leaf_parameters(params, 1, key)
    model = assemble_planar_vehicle(
        name,
        [Body(ms, None, 0.0, "sprung")],
        [
            Axle(
                0.0,
                0,
                mu,
                _number(params, "suspension_stiffness", key),
                _number(params, "suspension_damping", key, allow_zero=True, default=0.0),
                _number(params, "tyre_stiffness", key),
                _number(params, "tyre_damping", key, allow_zero=True, default=0.0),
                float(friction[0]),
                float(beta[0]),
            )
        ],
    )
    return _drop_dofs(model, [], {"axle_1": "unsprung_hop"})


def _drop_dofs(model: VehicleModel, drop: Collection[str], rename: Mapping[str, str]) -> VehicleModel:
    keep = [i for i, lab in enumerate(model.dof_labels) if lab not in drop]
    ix = np.ix_(keep, keep)
    return VehicleModel(
        name=model.name,
        dof_labels=tuple(rename.get(model.dof_labels[i], model.dof_labels[i]) for i in keep),
        mass=model.mass[ix],
        damping=model.damping[ix],
        stiffness=model.stiffness[ix],
        contact_offset=model.contact_offset,
        contact_attachment=model.contact_attachment[:, keep],
        contact_stiffness=model.contact_stiffness,
        contact_damping=model.contact_damping,
        static_contact_force=model.static_contact_force,
        physical_labels=tuple(rename.get(lab, lab) for lab in model.physical_labels)
        if model.physical_labels
        else None,
        physical_mass=model.physical_mass,
        transformation=None if model.transformation is None else model.transformation[:, keep],
        contact_lateral=model.contact_lateral,
        leaf_connectivity=None if model.leaf_connectivity is None else model.leaf_connectivity[:, keep],
        leaf_friction_force=model.leaf_friction_force,
        leaf_beta=model.leaf_beta,
        contact_axis=model.contact_axis,
    )


_AXLE_KEYS = (
    "axle_masses",
    "suspension_stiffness",
    "suspension_damping",
    "tyre_stiffness",
    "tyre_damping",
    "leaf_friction_force",
    "leaf_beta",
)


def _axle_positions(params: Mapping[str, Any], key: str) -> FloatArray:
    """Axle x [m] forward of the front axle from ``axle_spacings`` (front to rear)."""
    spac = numbers(params["axle_spacings"], f"{key}.axle_spacings", "axle spacings [m]", positive=True)
    return -np.concatenate([[0.0], np.cumsum(spac)])


def _sprung_loads(params: Mapping[str, Any], n: int, key: str) -> tuple[FloatArray, FloatArray, FloatArray]:
    loads = _per_axle(params, "axle_loads", n, key, allow_zero=False)
    masses = _per_axle(params, "axle_masses", n, key)
    sprung = loads - GRAVITY * masses
    if np.any(sprung <= 0):
        raise ScenarioError(f"{key}.axle_masses", "axle weight exceeds the axle load")
    return loads, masses, sprung


def rigid_truck(
    params: Mapping[str, Any], key: str = "parameters", name: str = "rigid_truck"
) -> VehicleModel:
    """One body on any number of axles (bounce, pitch, axle hop).

    Two equivalent parameter sets:

    * ``body_mass`` [kg], ``pitch_inertia`` [kg m²], ``axle_offsets`` [m from the body's
      centre of mass, positive forward] and the per-axle lists; the static axle loads follow
      from gravity;
    * ``axle_spacings`` [m, front to rear], ``axle_loads`` [N] and ``pitch_inertia`` (or
      ``pitch_radius_of_gyration`` [m]); the body mass and centre of mass follow from the
      loads, which the suspension preloads realise exactly (database form).

    Per-axle lists: ``axle_masses`` [kg], ``suspension_stiffness`` [N/m],
    ``suspension_damping`` [N s/m], ``tyre_stiffness`` [N/m], ``tyre_damping`` [N s/m];
    optionally ``leaf_friction_force`` [N] and ``leaf_beta`` [m] for multi-leaf springs with
    interleaf friction (:mod:`bridgevbi.vehicles.leaf_spring`; 0: a linear spring).
    """
    check_keys(params, _rigid_truck_keys(params), key, problem="unknown parameter")
    body_mass, inertia, x_cg, x, masses, static = _rigid_truck_body(params, key)
    n = x.size
    axles = _axles(params, x, [0] * n, masses, key)
    return assemble_planar_vehicle(
        name,
        [Body(body_mass, inertia if n > 1 else None, x_cg)],
        axles,
        static_contact_force=static,
        key=key,
        groups=_axle_groups(params, n, key),
    )


def _rigid_truck_keys(params: Mapping[str, Any]) -> set[str]:
    base = set(_AXLE_KEYS) | {"pitch_inertia", "pitch_radius_of_gyration", "axle_groups"}
    return base | (
        {"axle_spacings", "axle_loads"} if "axle_loads" in params else {"body_mass", "axle_offsets"}
    )


def _rigid_truck_body(
    params: Mapping[str, Any], key: str
) -> tuple[float, float, float, FloatArray, FloatArray, FloatArray | None]:
    """Body mass [kg], pitch inertia [kg m²], centre of mass x [m], axle x [m], axle masses
    [kg] and the static axle loads [N] (None: from gravity) of :func:`rigid_truck`'s
    parameters (either set)."""
    if "axle_loads" in params:
        if "axle_spacings" not in params:
            raise ScenarioError(f"{key}.axle_spacings", "missing (expected n_axles − 1 spacings [m])")
        x = _axle_positions(params, key)
        loads, masses, sprung = _sprung_loads(params, x.size, key)
        body_mass = sprung.sum() / GRAVITY
        x_cg = float((sprung * x).sum() / sprung.sum())
        static: FloatArray | None = loads
    else:
        if "axle_offsets" not in params:
            raise ScenarioError(f"{key}.axle_offsets", "missing (expected one offset per axle [m])")
        offsets = numbers(params["axle_offsets"], f"{key}.axle_offsets", "axle offsets [m]")
        if np.any(np.diff(offsets) >= 0):
            raise ScenarioError(
                f"{key}.axle_offsets", "expected offsets from front to rear (strictly decreasing) [m]"
            )
        x = offsets - offsets[0]
        x_cg = -float(offsets[0])
        body_mass = _number(params, "body_mass", key)
        masses = _per_axle(params, "axle_masses", x.size, key)
        static = None
    if "pitch_inertia" in params:
        inertia = _number(params, "pitch_inertia", key)
    elif "pitch_radius_of_gyration" in params:
        inertia = body_mass * _number(params, "pitch_radius_of_gyration", key) ** 2
    else:
        raise ScenarioError(f"{key}.pitch_inertia", "missing (expected [kg m²])")
    return body_mass, inertia, x_cg, x, masses, static


#: Per-axle quantities of a spatial vehicle that may be given per side (``<name>_left``,
#: ``<name>_right``, one value per axle each) instead of per axle (``<name>``: both sides
#: together, shared equally).
_SIDED_KEYS = (
    "suspension_stiffness",
    "suspension_damping",
    "tyre_stiffness",
    "tyre_damping",
    "leaf_friction_force",
)


def _sides(params: Mapping[str, Any], name: str, n: int, key: str) -> tuple[FloatArray, FloatArray]:
    """Left and right values of ``name`` per axle: ``name_left`` and ``name_right``, or half
    of ``name`` each (stiffness must be positive, damping may be zero or absent)."""
    positive = name.endswith("stiffness") and not name.startswith("leaf")
    left, right = f"{name}_left", f"{name}_right"
    if left in params or right in params:
        if name in params:
            raise ScenarioError(
                f"{key}.{name}", f"give either {name} (per axle) or {left} and {right}, not both"
            )
        missing = right if left in params else left
        if missing not in params:
            raise ScenarioError(
                f"{key}.{missing}", f"missing (expected one number per axle, {n}, with the other side)"
            )
        return tuple(  # type: ignore[return-value]
            _per_axle(params, k, n, key, allow_zero=not positive) for k in (left, right)
        )
    total = _per_axle(params, name, n, key, allow_zero=not positive, default=None if positive else 0.0)
    return 0.5 * total, 0.5 * total


#: Per-axle lateral springs and dampers of a spatial vehicle (:mod:`bridgevbi.vehicles.spatial`
#: eq. 2), per axle or per side like :data:`_SIDED_KEYS`; without ``lateral_tyre_stiffness``
#: the vehicle has no lateral DOFs.
_LATERAL_KEYS = (
    "lateral_suspension_stiffness",
    "lateral_suspension_damping",
    "lateral_tyre_stiffness",
    "lateral_tyre_damping",
)

#: Per-axle keys of the spatial builders beyond the planar ones.
_SPATIAL_AXLE_KEYS = (
    {"track_width", "axle_roll_inertia", "suspension_spacing", "lateral_spring_height"}
    | {f"{k}_{side}" for k in _SIDED_KEYS for side in ("left", "right")}
    | {f"{k}{side}" for k in _LATERAL_KEYS for side in ("", "_left", "_right")}
)


def _spatial_axles(
    params: Mapping[str, Any], x: FloatArray, body_of_axle: Sequence[int], masses: FloatArray, key: str
) -> list[SpatialAxle]:
    """The axles of a spatial builder: track width, suspension spacing, axle roll inertia and
    each side's springs and dampers (:func:`rigid_truck_3d`'s keys)."""
    n = x.size
    if np.any(masses <= 0):
        raise ScenarioError(f"{key}.axle_masses", "expected positive axle masses [kg]")
    track = _per_axle(params, "track_width", n, key, allow_zero=False)
    spacing = (
        _per_axle(params, "suspension_spacing", n, key, allow_zero=False)
        if "suspension_spacing" in params
        else track
    )
    axle_roll = (
        _per_axle(params, "axle_roll_inertia", n, key, allow_zero=False)
        if "axle_roll_inertia" in params
        else masses * (track / 2) ** 2
    )
    values = {k: _sides(params, k, n, key) for k in _SIDED_KEYS}
    lateral = _has_lateral_tyres(params)
    stray = [k for k in params if k.startswith("lateral_") and k != "lateral_spring_height"]
    if stray and not lateral:
        raise ScenarioError(
            f"{key}.{stray[0]}",
            "given without lateral_tyre_stiffness: a vehicle has lateral DOFs only with lateral tyres",
        )
    for k in _LATERAL_KEYS:
        values[k] = _sides(params, k, n, key) if lateral else (np.zeros(n), np.zeros(n))
    friction = values["leaf_friction_force"]
    if np.any(friction[0] > 0) or np.any(friction[1] > 0):
        beta = _per_axle(params, "leaf_beta", n, key)
        if np.any(((friction[0] > 0) | (friction[1] > 0)) & ~(beta > 0)):
            raise ScenarioError(
                f"{key}.leaf_beta", "expected a positive beta [m] for every axle with a leaf_friction_force"
            )
    elif "leaf_beta" in params:
        raise ScenarioError(f"{key}.leaf_beta", "given without a leaf_friction_force: no leaf spring uses it")
    else:
        beta = np.zeros(n)

    def side(i: int, s: int) -> Side:
        return Side(
            **{k: float(values[k][s][i]) for k in (*_SIDED_KEYS, *_LATERAL_KEYS)}, leaf_beta=float(beta[i])
        )

    return [
        SpatialAxle(
            float(x[i]),
            body_of_axle[i],
            float(masses[i]),
            float(axle_roll[i]),
            float(track[i]),
            float(spacing[i]),
            side(i, 0),
            side(i, 1),
        )
        for i in range(n)
    ]


def rigid_truck_3d(
    params: Mapping[str, Any], key: str = "parameters", name: str = "rigid_truck_3d"
) -> VehicleModel:
    """:func:`rigid_truck` with a left and a right wheel per axle: bounce, pitch and roll of the
    body, hop and roll of every axle (3 + 2 n_axles DOFs, :mod:`bridgevbi.vehicles.spatial`).

    Parameters: those of :func:`rigid_truck` (per-axle values are for the whole axle, each
    side taking half), plus

    * ``track_width`` [m]: the lateral distance between an axle's tyre contacts, one value
      or one per axle;
    * ``roll_inertia`` [kg m²] of the body about its centre of mass (or
      ``roll_radius_of_gyration`` [m]);
    * ``axle_roll_inertia`` [kg m²] per axle, optional; default m_a (b/2)², the two halves
      of the axle's mass at its wheels (an upper bound; axle roll is far above the bridge's
      frequencies either way);
    * ``suspension_spacing`` [m] per axle, optional; default the track width;
    * per side, where the sides differ: ``suspension_stiffness_left`` and
      ``suspension_stiffness_right`` (and likewise ``suspension_damping``,
      ``tyre_stiffness``, ``tyre_damping``), one value per axle each, instead of the
      per-axle value;
    * lateral DOFs (the body's and each wheel's lateral motion,
      :mod:`bridgevbi.vehicles.spatial` eq. 2), optional: ``lateral_tyre_stiffness`` and
      ``lateral_suspension_stiffness`` [N/m], ``lateral_tyre_damping`` and
      ``lateral_suspension_damping`` [N s/m], per axle (both sides, shared equally) or
      per side (``_left``/``_right``), ``lateral_spring_height`` [m] of the upper
      lateral springs above the body's roll axis (default 0: no roll–lateral coupling),
      and ``yaw_inertia`` [kg m²] of the body (optional: a yaw DOF; neither source paper
      has one).
    """
    spatial_keys = {"roll_inertia", "roll_radius_of_gyration", "yaw_inertia"}
    check_keys(
        params,
        _rigid_truck_keys(params) | _SPATIAL_AXLE_KEYS | spatial_keys,
        key,
        problem="unknown parameter",
    )
    body_mass, inertia, x_cg, x, masses, static = _rigid_truck_body(params, key)
    if x.size < 2:
        raise ScenarioError(f"{key}.axle_offsets", "a rigid_truck_3d needs at least two axles")
    if "roll_inertia" in params:
        roll = _number(params, "roll_inertia", key)
    elif "roll_radius_of_gyration" in params:
        roll = body_mass * _number(params, "roll_radius_of_gyration", key) ** 2
    else:
        raise ScenarioError(f"{key}.roll_inertia", "missing (expected the body's roll inertia [kg m²])")
    axles = _spatial_axles(params, x, [0] * x.size, masses, key)
    return assemble_spatial_vehicle(
        name,
        [
            SpatialBody(
                body_mass,
                inertia,
                roll,
                x_cg,
                lateral_spring_height=_spring_height(params, key),
                yaw_inertia=_yaw_inertia(params, "yaw_inertia", key),
            )
        ],
        axles,
        static,
        key,
        groups=_axle_groups(params, x.size, key),
    )


def _has_lateral_tyres(params: Mapping[str, Any]) -> bool:
    """Whether ``params`` give lateral tyres (per axle or per side): lateral DOFs."""
    return any(f"lateral_tyre_stiffness{side}" in params for side in ("", "_left", "_right"))


def _lateral_body_value(
    params: Mapping[str, Any], names: Sequence[str], key: str, unit: str, **kind: bool
) -> float:
    """The first of ``names`` given (a body's lateral-DOF quantity), default 0; refused
    without lateral tyres, which it would not act on."""
    name = next((n for n in names if n in params), None)
    if name is None:
        return 0.0
    if not _has_lateral_tyres(params):
        raise ScenarioError(
            f"{key}.{name}", "given without lateral_tyre_stiffness: the vehicle has no lateral DOFs"
        )
    return number_field(params, name, key, unit, **kind)


def _spring_height(params: Mapping[str, Any], key: str, body: str = "") -> float:
    """``<body>_lateral_spring_height`` or else ``lateral_spring_height`` [m] (default 0)."""
    names = [f"{body}_lateral_spring_height", "lateral_spring_height"] if body else ["lateral_spring_height"]
    return _lateral_body_value(params, names, key, "m")


def _yaw_inertia(params: Mapping[str, Any], name: str, key: str) -> float:
    """A body's yaw inertia [kg m²] (default 0: no yaw DOF)."""
    return _lateral_body_value(params, [name], key, "kg m^2", positive=True)


def _axles(
    params: Mapping[str, Any], x: FloatArray, body_of_axle: Sequence[int], masses: FloatArray, key: str
) -> list[Axle]:
    n = x.size
    ks = _per_axle(params, "suspension_stiffness", n, key, allow_zero=False)
    cs = _per_axle(params, "suspension_damping", n, key, default=0.0)
    kt = _per_axle(params, "tyre_stiffness", n, key, allow_zero=False)
    ct = _per_axle(params, "tyre_damping", n, key, default=0.0)
    friction, beta = _leaf_parameters(params, n, key)
    if np.any(masses <= 0):
        raise ScenarioError(f"{key}.axle_masses", "expected positive axle masses [kg]")
    return [
        Axle(float(x[i]), body_of_axle[i], float(masses[i]), ks[i], cs[i], kt[i], ct[i], friction[i], beta[i])
        for i in range(n)
    ]


#: Distance [m] between the fifth wheel and the tractor's rearmost axle above which a
#: warning is given. Assumption: a fifth wheel sits a few decimetres ahead of the rear axle
#: or over the tandem's centre (the tractors of the database: 0.5-0.9 m ahead of the rear axle);
#: 1.5 m leaves room for long tractors and catches a position given from the wrong end.
KINGPIN_OFFSET_WARNING = 1.5


def tractor_semitrailer(
    params: Mapping[str, Any], key: str = "parameters", name: str = "tractor_semitrailer"
) -> VehicleModel:
    """Tractor and semitrailer joined at the fifth wheel (bounce and pitch of the tractor,
    pitch of the trailer, hop of every axle: n_axles + 3 DOFs).

    Parameters (all per-axle lists front to rear): ``axle_spacings`` [m], ``axle_loads``
    [N], ``tractor_axles`` (how many of the front axles belong to the tractor),
    ``kingpin_position`` [m behind the front axle], ``tractor_body_mass`` [kg],
    ``tractor_pitch_inertia`` and ``trailer_pitch_inertia`` [kg m²] (or ``*_radius_of_gyration``
    [m]) and the per-axle lists of :func:`rigid_truck`.  The trailer mass, both centres of
    mass and the kingpin load follow from statics.
    """
    check_keys(params, _TRACTOR_KEYS, key, problem="unknown parameter")
    t = _tractor_semitrailer_parts(params, key)
    bodies = [
        Body(t.tractor_mass, t.tractor_pitch, t.tractor_x, "tractor"),
        Body(t.trailer_mass, t.trailer_pitch, t.trailer_x, "trailer"),
    ]
    axles = _axles(params, t.x, t.body_of_axle, t.masses, key)
    return assemble_planar_vehicle(
        name,
        bodies,
        axles,
        kingpin=t.kingpin,
        static_contact_force=t.loads,
        key=key,
        groups=_axle_groups(params, t.x.size, key),
    )


_TRACTOR_KEYS = set(_AXLE_KEYS) | {
    "axle_groups",
    "axle_spacings",
    "axle_loads",
    "tractor_axles",
    "kingpin_position",
    "tractor_body_mass",
    "tractor_pitch_inertia",
    "trailer_pitch_inertia",
    "tractor_radius_of_gyration",
    "trailer_radius_of_gyration",
}


class _TractorSemitrailer(NamedTuple):
    """The statics of a tractor–semitrailer from its parameters (:func:`tractor_semitrailer`):
    axle x [m], axle masses [kg], static axle loads [N], the body each axle hangs from,
    kingpin x [m], and each body's mass [kg], pitch inertia [kg m²] and centre of mass x [m]."""

    x: FloatArray
    masses: FloatArray
    loads: FloatArray
    body_of_axle: list[int]
    kingpin: float
    tractor_mass: float
    tractor_pitch: float
    tractor_x: float
    trailer_mass: float
    trailer_pitch: float
    trailer_x: float


def _tractor_semitrailer_parts(params: Mapping[str, Any], key: str) -> _TractorSemitrailer:
    for req in ("axle_spacings", "axle_loads", "tractor_axles", "kingpin_position", "tractor_body_mass"):
        if req not in params:
            raise ScenarioError(f"{key}.{req}", "missing")
    x = _axle_positions(params, key)
    n = x.size
    nt = integer(
        params["tractor_axles"],
        f"{key}.tractor_axles",
        f"an integer between 1 and {n - 1}",
        low=1,
        high=n - 1,
        whole_floats=True,
    )
    loads, masses, sprung = _sprung_loads(params, n, key)
    xk = -_number(params, "kingpin_position", key, allow_zero=True)
    if not x[nt] < xk < x[0]:
        raise ScenarioError(
            f"{key}.kingpin_position",
            f"{-xk:g} m behind the front axle is outside the vehicle's wheelbase up to "
            f"the trailer's first axle ({-x[nt]:g} m); the fifth wheel sits on the tractor",
        )
    if abs(xk - x[nt - 1]) > KINGPIN_OFFSET_WARNING:
        warn_input(
            f"{key}.kingpin_position",
            f"{-xk:g} m behind the front axle is {abs(xk - x[nt - 1]):.3g} m from the tractor's "
            f"rear axle ({-x[nt - 1]:g} m); fifth wheels usually sit within "
            f"{KINGPIN_OFFSET_WARNING:g} m of it",
        )
    mt = _number(params, "tractor_body_mass", key)
    kingpin_load = sprung[:nt].sum() - mt * GRAVITY
    if kingpin_load <= 0:
        raise ScenarioError(
            f"{key}.tractor_body_mass", "the tractor body alone outweighs the tractor axle loads"
        )
    ms = (sprung[nt:].sum() + kingpin_load) / GRAVITY
    x_t = ((sprung[:nt] * x[:nt]).sum() - kingpin_load * xk) / (mt * GRAVITY)
    x_s = ((sprung[nt:] * x[nt:]).sum() + kingpin_load * xk) / (ms * GRAVITY)
    return _TractorSemitrailer(
        x,
        masses,
        loads,
        [0] * nt + [1] * (n - nt),
        float(xk),
        float(mt),
        _inertia(params, "tractor", "pitch", mt, key),
        float(x_t),
        float(ms),
        _inertia(params, "trailer", "pitch", ms, key),
        float(x_s),
    )


def _inertia(params: Mapping[str, Any], prefix: str, motion: str, mass: float, key: str) -> float:
    """``<prefix>_<motion>_inertia`` [kg m²], or ``mass`` times ``<prefix>_radius_of_gyration``
    (pitch) or ``<prefix>_roll_radius_of_gyration`` (roll) [m] squared."""
    radius = f"{prefix}_radius_of_gyration" if motion == "pitch" else f"{prefix}_roll_radius_of_gyration"
    if f"{prefix}_{motion}_inertia" in params:
        return _number(params, f"{prefix}_{motion}_inertia", key)
    if radius in params:
        return mass * _number(params, radius, key) ** 2
    raise ScenarioError(f"{key}.{prefix}_{motion}_inertia", "missing (expected [kg m²])")


def tractor_semitrailer_3d(
    params: Mapping[str, Any], key: str = "parameters", name: str = "tractor_semitrailer_3d"
) -> VehicleModel:
    """:func:`tractor_semitrailer` with a left and a right wheel per axle: bounce, pitch and
    roll of the tractor, pitch and roll of the trailer (its bounce follows at the kingpin),
    hop and roll of every axle (5 + 2 n_axles DOFs, :mod:`bridgevbi.vehicles.spatial`; the
    fifth wheel lets the trailer roll against the tractor, as in Nassif & Liu 2004).

    Parameters: those of :func:`tractor_semitrailer`, plus ``track_width`` [m] (one, or one
    per axle), ``tractor_roll_inertia`` and ``trailer_roll_inertia`` [kg m²] (or
    ``tractor_roll_radius_of_gyration``, ``trailer_roll_radius_of_gyration`` [m]), and the
    optional ``axle_roll_inertia``, ``suspension_spacing``, per-side
    ``<quantity>_left``/``_right`` lists and lateral keys of :func:`rigid_truck_3d`
    (``lateral_spring_height`` for both bodies, or ``tractor_lateral_spring_height`` and
    ``trailer_lateral_spring_height`` for each, ``tractor_yaw_inertia`` and
    ``trailer_yaw_inertia`` [kg m²] for their optional yaw DOFs; the fifth wheel couples
    the bodies vertically only, as Zhou & Chen's 19 DOFs).
    """
    spatial_keys = {
        "track_width",
        "tractor_roll_inertia",
        "trailer_roll_inertia",
        "tractor_roll_radius_of_gyration",
        "trailer_roll_radius_of_gyration",
        "tractor_yaw_inertia",
        "trailer_yaw_inertia",
        "tractor_lateral_spring_height",
        "trailer_lateral_spring_height",
    }
    check_keys(params, _TRACTOR_KEYS | _SPATIAL_AXLE_KEYS | spatial_keys, key, problem="unknown parameter")
    t = _tractor_semitrailer_parts(params, key)
    bodies = [
        SpatialBody(
            t.tractor_mass,
            t.tractor_pitch,
            _inertia(params, "tractor", "roll", t.tractor_mass, key),
            t.tractor_x,
            "tractor",
            _spring_height(params, key, "tractor"),
            _yaw_inertia(params, "tractor_yaw_inertia", key),
        ),
        SpatialBody(
            t.trailer_mass,
            t.trailer_pitch,
            _inertia(params, "trailer", "roll", t.trailer_mass, key),
            t.trailer_x,
            "trailer",
            _spring_height(params, key, "trailer"),
            _yaw_inertia(params, "trailer_yaw_inertia", key),
        ),
    ]
    axles = _spatial_axles(params, t.x, t.body_of_axle, t.masses, key)
    return assemble_spatial_vehicle(
        name, bodies, axles, t.loads, key, kingpin=t.kingpin, groups=_axle_groups(params, t.x.size, key)
    )


class VehicleBuilder(Protocol):
    """The signature of a vehicle builder (the functions of :data:`MODEL_BUILDERS`)."""

    def __call__(self, params: Mapping[str, Any], key: str = ..., name: str = ...) -> VehicleModel: ...


MODEL_BUILDERS: dict[str, VehicleBuilder] = {
    "moving_force": moving_force,
    "sprung_mass": sprung_mass,
    "quarter_car": quarter_car,
    "rigid_truck": rigid_truck,
    "rigid_truck_3d": rigid_truck_3d,
    "tractor_semitrailer": tractor_semitrailer,
    "tractor_semitrailer_3d": tractor_semitrailer_3d,
}
"""Scenario ``model`` names and the functions that build them from ``parameters``."""
