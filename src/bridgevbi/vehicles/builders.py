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

import numpy as np

from bridgevbi.errors import ScenarioError, warn_input
from bridgevbi.vehicles.assembly import Axle, Body, assemble_planar_vehicle
from bridgevbi.vehicles.model import GRAVITY, VehicleModel


def _number(params, name, key, positive=True, allow_zero=False, default=None):
    if name not in params:
        if default is not None:
            return float(default)
        raise ScenarioError(f"{key}.{name}", "missing (expected a number)")
    v = params[name]
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise ScenarioError(f"{key}.{name}", f"expected a number, got {v!r}") from None
    if not np.isfinite(v) or (positive and (v < 0 or (v == 0 and not allow_zero))):
        kind = "a non-negative" if allow_zero else "a positive"
        raise ScenarioError(f"{key}.{name}", f"expected {kind} finite number, got {v!r}")
    return v


def number_list(value, key: str, what: str = "numbers") -> np.ndarray:
    """``value`` as a flat, non-empty array of finite floats, else an error naming ``key``.

    One reader for every list of a vehicle (axle loads, spacings, offsets, per-axle
    properties): a nested, empty or non-numeric list must stop here with the key, not in
    numpy or in the compiled kernel.
    """
    shown = repr(value) if len(repr(value)) <= 60 else repr(value)[:57] + "..."
    if isinstance(value, (str, bytes, dict)) or value is None:
        raise ScenarioError(key, f"expected a list of {what}, got {shown}")
    try:
        arr = np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise ScenarioError(key, f"expected a flat list of {what}, got {shown}") from None
    if arr.ndim != 1:
        raise ScenarioError(key, f"expected a flat list of {what}, got a nested list {shown}")
    if arr.size == 0:
        raise ScenarioError(key, f"expected at least one of {what}, got an empty list")
    if not np.all(np.isfinite(arr)):
        raise ScenarioError(key, f"expected finite {what}, got {arr.tolist()}")
    return arr


def _per_axle(params, name, n, key, allow_zero=True, default=None):
    if name not in params:
        if default is not None:
            return np.full(n, float(default))
        raise ScenarioError(f"{key}.{name}", f"missing (expected one number per axle, {n})")
    v = params[name]
    arr = number_list(v, f"{key}.{name}", "numbers (one per axle)")
    if arr.size == 1 and n > 1:
        arr = np.repeat(arr, n)
    if arr.size != n:
        raise ScenarioError(f"{key}.{name}", f"expected {n} values (one per axle), got {arr.size}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0) or (not allow_zero and np.any(arr == 0)):
        raise ScenarioError(f"{key}.{name}", f"expected {'non-negative' if allow_zero else 'positive'} "
                                             f"finite numbers, got {arr.tolist()}")
    return arr


def _check_keys(params, allowed, key):
    unknown = sorted(set(params) - set(allowed))
    if unknown:
        raise ScenarioError(f"{key}.{unknown[0]}", f"unknown parameter; expected one of {sorted(allowed)}")


def moving_force(params: dict, key: str = "parameters", name: str = "moving_force") -> VehicleModel:
    """A constant force without dynamics: ``{load [N]}`` or ``{axle_loads [N], axle_spacings [m]}``."""
    _check_keys(params, {"load", "axle_loads", "axle_spacings"}, key)
    if "axle_loads" in params:
        loads = number_list(params["axle_loads"], f"{key}.axle_loads", "axle loads [N]")
        n = loads.size
        spacings = _per_axle(params, "axle_spacings", n - 1, key) if n > 1 else np.zeros(0)
        offsets = -np.concatenate([[0.0], np.cumsum(spacings)])
        if np.any(loads <= 0) or not np.all(np.isfinite(loads)):
            raise ScenarioError(f"{key}.axle_loads", "expected positive finite forces [N]")
    else:
        loads = np.array([_number(params, "load", key)])
        offsets = np.zeros(1)
    n = loads.size
    return VehicleModel(
        name=name, dof_labels=(), mass=np.zeros((0, 0)), damping=np.zeros((0, 0)),
        stiffness=np.zeros((0, 0)), contact_offset=offsets,
        contact_attachment=np.zeros((n, 0)), contact_stiffness=np.zeros(n),
        contact_damping=np.zeros(n), static_contact_force=loads,
    )


def sprung_mass(params: dict, key: str = "parameters", name: str = "sprung_mass") -> VehicleModel:
    """A mass on a spring–damper with a massless wheel: ``{mass [kg], stiffness [N/m], damping [N s/m]}``."""
    _check_keys(params, {"mass", "stiffness", "damping"}, key)
    m = _number(params, "mass", key)
    k = _number(params, "stiffness", key)
    c = _number(params, "damping", key, allow_zero=True, default=0.0)
    return assemble_planar_vehicle(
        name, [Body(m, None, 0.0, "mass")], [Axle(0.0, 0, 0.0, k, c, 0.0, 0.0)])


def quarter_car(params: dict, key: str = "parameters", name: str = "quarter_car") -> VehicleModel:
    """Sprung and unsprung mass with suspension and tyre spring–dampers."""
    allowed = {"sprung_mass", "unsprung_mass", "suspension_stiffness", "suspension_damping",
               "tyre_stiffness", "tyre_damping"}
    _check_keys(params, allowed, key)
    ms = _number(params, "sprung_mass", key)
    mu = _number(params, "unsprung_mass", key)
    model = assemble_planar_vehicle(
        name, [Body(ms, None, 0.0, "sprung")],
        [Axle(0.0, 0, mu, _number(params, "suspension_stiffness", key),
              _number(params, "suspension_damping", key, allow_zero=True, default=0.0),
              _number(params, "tyre_stiffness", key),
              _number(params, "tyre_damping", key, allow_zero=True, default=0.0))])
    return _drop_dofs(model, [], {"axle_1": "unsprung_hop"})


def _drop_dofs(model: VehicleModel, drop, rename) -> VehicleModel:
    keep = [i for i, lab in enumerate(model.dof_labels) if lab not in drop]
    ix = np.ix_(keep, keep)
    return VehicleModel(
        name=model.name, dof_labels=tuple(rename.get(model.dof_labels[i], model.dof_labels[i]) for i in keep),
        mass=model.mass[ix], damping=model.damping[ix], stiffness=model.stiffness[ix],
        contact_offset=model.contact_offset, contact_attachment=model.contact_attachment[:, keep],
        contact_stiffness=model.contact_stiffness, contact_damping=model.contact_damping,
        static_contact_force=model.static_contact_force,
        physical_labels=tuple(rename.get(lab, lab) for lab in model.physical_labels)
        if model.physical_labels else None,
        physical_mass=model.physical_mass,
        transformation=None if model.transformation is None else model.transformation[:, keep],
    )


_AXLE_KEYS = ("axle_masses", "suspension_stiffness", "suspension_damping", "tyre_stiffness",
              "tyre_damping")


def _axle_positions(params, key):
    """Axle x [m] forward of the front axle from ``axle_spacings`` (front to rear)."""
    spac = number_list(params["axle_spacings"], f"{key}.axle_spacings", "axle spacings [m]")
    if np.any(spac <= 0):
        raise ScenarioError(f"{key}.axle_spacings", "expected positive spacings [m]")
    return -np.concatenate([[0.0], np.cumsum(spac)])


def _sprung_loads(params, n, key):
    loads = _per_axle(params, "axle_loads", n, key, allow_zero=False)
    masses = _per_axle(params, "axle_masses", n, key)
    sprung = loads - GRAVITY * masses
    if np.any(sprung <= 0):
        raise ScenarioError(f"{key}.axle_masses", "axle weight exceeds the axle load")
    return loads, masses, sprung


def rigid_truck(params: dict, key: str = "parameters", name: str = "rigid_truck") -> VehicleModel:
    """One body on any number of axles (bounce, pitch, axle hop).

    Two equivalent parameter sets:

    * ``body_mass`` [kg], ``pitch_inertia`` [kg m²], ``axle_offsets`` [m from the body's
      centre of mass, positive forward] and the per-axle lists; the static axle loads follow
      from gravity;
    * ``axle_spacings`` [m, front to rear], ``axle_loads`` [N] and ``pitch_inertia`` (or
      ``pitch_radius_of_gyration`` [m]); the body mass and centre of mass follow from the
      loads, which the suspension preloads realise exactly (database form).

    Per-axle lists: ``axle_masses`` [kg], ``suspension_stiffness`` [N/m],
    ``suspension_damping`` [N s/m], ``tyre_stiffness`` [N/m], ``tyre_damping`` [N s/m].
    """
    base = set(_AXLE_KEYS) | {"pitch_inertia", "pitch_radius_of_gyration"}
    if "axle_loads" in params:
        _check_keys(params, base | {"axle_spacings", "axle_loads"}, key)
        if "axle_spacings" not in params:
            raise ScenarioError(f"{key}.axle_spacings", "missing (expected n_axles − 1 spacings [m])")
        x = _axle_positions(params, key)
        loads, masses, sprung = _sprung_loads(params, x.size, key)
        body_mass = sprung.sum() / GRAVITY
        x_cg = float((sprung * x).sum() / sprung.sum())
        static = loads
    else:
        _check_keys(params, base | {"body_mass", "axle_offsets"}, key)
        if "axle_offsets" not in params:
            raise ScenarioError(f"{key}.axle_offsets", "missing (expected one offset per axle [m])")
        offsets = number_list(params["axle_offsets"], f"{key}.axle_offsets", "axle offsets [m]")
        if np.any(np.diff(offsets) >= 0):
            raise ScenarioError(f"{key}.axle_offsets", "expected offsets from front to rear "
                                                      "(strictly decreasing) [m]")
        x = offsets - offsets[0]
        x_cg = -float(offsets[0])
        body_mass = _number(params, "body_mass", key)
        masses = _per_axle(params, "axle_masses", x.size, key)
        static = None
    n = x.size
    if "pitch_inertia" in params:
        inertia = _number(params, "pitch_inertia", key)
    elif "pitch_radius_of_gyration" in params:
        inertia = body_mass * _number(params, "pitch_radius_of_gyration", key) ** 2
    else:
        raise ScenarioError(f"{key}.pitch_inertia", "missing (expected [kg m²])")
    axles = _axles(params, x, [0] * n, masses, key)
    return assemble_planar_vehicle(name, [Body(body_mass, inertia if n > 1 else None, x_cg)],
                                   axles, static_contact_force=static, key=key)


def _axles(params, x, body_of_axle, masses, key):
    n = x.size
    ks = _per_axle(params, "suspension_stiffness", n, key, allow_zero=False)
    cs = _per_axle(params, "suspension_damping", n, key, default=0.0)
    kt = _per_axle(params, "tyre_stiffness", n, key, allow_zero=False)
    ct = _per_axle(params, "tyre_damping", n, key, default=0.0)
    if np.any(masses <= 0):
        raise ScenarioError(f"{key}.axle_masses", "expected positive axle masses [kg]")
    return [Axle(float(x[i]), body_of_axle[i], float(masses[i]), ks[i], cs[i], kt[i], ct[i])
            for i in range(n)]


#: Distance [m] between the fifth wheel and the tractor's rearmost axle above which a
#: warning is given. Assumption: a fifth wheel sits a few decimetres ahead of the rear axle
#: or over the tandem's centre (the tractors of the database: 0.5-0.9 m ahead of the rear axle);
#: 1.5 m leaves room for long tractors and catches a position given from the wrong end.
KINGPIN_OFFSET_WARNING = 1.5


def tractor_semitrailer(params: dict, key: str = "parameters",
                        name: str = "tractor_semitrailer") -> VehicleModel:
    """Tractor and semitrailer joined at the fifth wheel (bounce and pitch of the tractor,
    pitch of the trailer, hop of every axle: n_axles + 3 DOFs).

    Parameters (all per-axle lists front to rear): ``axle_spacings`` [m], ``axle_loads``
    [N], ``tractor_axles`` (how many of the front axles belong to the tractor),
    ``kingpin_position`` [m behind the front axle], ``tractor_body_mass`` [kg],
    ``tractor_pitch_inertia`` and ``trailer_pitch_inertia`` [kg m²] (or ``*_radius_of_gyration``
    [m]) and the per-axle lists of :func:`rigid_truck`.  The trailer mass, both centres of
    mass and the kingpin load follow from statics.
    """
    allowed = set(_AXLE_KEYS) | {"axle_spacings", "axle_loads", "tractor_axles", "kingpin_position",
                                 "tractor_body_mass", "tractor_pitch_inertia", "trailer_pitch_inertia",
                                 "tractor_radius_of_gyration", "trailer_radius_of_gyration"}
    _check_keys(params, allowed, key)
    for req in ("axle_spacings", "axle_loads", "tractor_axles", "kingpin_position", "tractor_body_mass"):
        if req not in params:
            raise ScenarioError(f"{key}.{req}", "missing")
    x = _axle_positions(params, key)
    n = x.size
    nt = params["tractor_axles"]
    if isinstance(nt, float) and nt.is_integer():
        nt = int(nt)
    if isinstance(nt, bool) or not isinstance(nt, (int, np.integer)) or not 1 <= nt < n:
        raise ScenarioError(f"{key}.tractor_axles", f"expected an integer between 1 and {n - 1}")
    loads, masses, sprung = _sprung_loads(params, n, key)
    xk = -_number(params, "kingpin_position", key, allow_zero=True)
    if not x[nt] < xk < x[0]:
        raise ScenarioError(f"{key}.kingpin_position",
                            f"{-xk:g} m behind the front axle is outside the vehicle's wheelbase up to "
                            f"the trailer's first axle ({-x[nt]:g} m); the fifth wheel sits on the tractor")
    if abs(xk - x[nt - 1]) > KINGPIN_OFFSET_WARNING:
        warn_input(f"{key}.kingpin_position",
                   f"{-xk:g} m behind the front axle is {abs(xk - x[nt - 1]):.3g} m from the tractor's "
                   f"rear axle ({-x[nt - 1]:g} m); fifth wheels usually sit within "
                   f"{KINGPIN_OFFSET_WARNING:g} m of it")
    mt = _number(params, "tractor_body_mass", key)
    kingpin_load = sprung[:nt].sum() - mt * GRAVITY
    if kingpin_load <= 0:
        raise ScenarioError(f"{key}.tractor_body_mass",
                            "the tractor body alone outweighs the tractor axle loads")
    ms = (sprung[nt:].sum() + kingpin_load) / GRAVITY
    x_t = ((sprung[:nt] * x[:nt]).sum() - kingpin_load * xk) / (mt * GRAVITY)
    x_s = ((sprung[nt:] * x[nt:]).sum() + kingpin_load * xk) / (ms * GRAVITY)

    def inertia(prefix, mass):
        if f"{prefix}_pitch_inertia" in params:
            return _number(params, f"{prefix}_pitch_inertia", key)
        if f"{prefix}_radius_of_gyration" in params:
            return mass * _number(params, f"{prefix}_radius_of_gyration", key) ** 2
        raise ScenarioError(f"{key}.{prefix}_pitch_inertia", "missing (expected [kg m²])")

    bodies = [Body(mt, inertia("tractor", mt), x_t, "tractor"),
              Body(ms, inertia("trailer", ms), x_s, "trailer")]
    axles = _axles(params, x, [0] * nt + [1] * (n - nt), masses, key)
    return assemble_planar_vehicle(name, bodies, axles, kingpin=xk, static_contact_force=loads, key=key)


MODEL_BUILDERS = {
    "moving_force": moving_force,
    "sprung_mass": sprung_mass,
    "quarter_car": quarter_car,
    "rigid_truck": rigid_truck,
    "tractor_semitrailer": tractor_semitrailer,
}
"""Scenario ``model`` names and the functions that build them from ``parameters``."""
