"""Checks that an event means what its input says, before it is solved.

A schema can say that a time step is positive; it cannot say that 1 s is too coarse for a
bridge whose first mode has a period of 0.4 s, that a vehicle placed beyond the deck and
driving away never loads it, or that β = 0.01 makes Newmark's method blow up. Such input
would otherwise become a plausible-looking number (a DAF of 0.99, NaN, or 4.7e160 mm). The
rule here: input that cannot mean anything is a :class:`~bridgevbi.errors.ScenarioError`
naming the key; input that can, but is doubtful, runs with an
:class:`~bridgevbi.errors.InputWarning` that says why and what is usual.

Thresholds and their reasons
----------------------------
- Newmark's method with γ ≥ 1/2 is unconditionally stable for 2β ≥ γ; otherwise only for
  ω Δt ≤ Ω_crit = 1/√(γ/2 − β) (undamped; Hughes 1987, *The finite element method*,
  ch. 9; Bathe 1996, sec. 9.4), which the highest frequency of the model (the bridge's
  highest mode or a vehicle's highest mode, uncoupled) must satisfy, else an error.
- Resolution (warnings): at least 10 steps per period of the first bridge mode and of the
  vehicles' lowest mode (the largest of 10 samples per period of a sinusoid is at least
  cos(π/10) = 0.951 of its peak, and the average-acceleration rule lengthens the period by
  (ωΔt)²/12 = 3.3 %, Bathe 1996, fig. 9.3); at least 4 per period of the vehicles' highest
  mode (axle hop, which shapes the contact force but not the deck's peak); at least 4 steps
  while a vehicle crosses a road feature (bump, sine wavelength, ramp).
- A vehicle that never overlaps the deck in the simulated time is a warning; when no
  vehicle does, an error. A vehicle that overlaps the deck in continuous time but at no
  time step jumps it (v Δt longer than deck plus vehicle): an error; fewer than 10 steps on
  the deck: a warning.
- Memory: the arrays of a run are estimated before they are allocated and a run needing
  more than half of this machine's memory is refused with the estimate; a built-in beam is
  refused above 20 000 degrees of freedom (its dense eigen-solve needs 2 × 3.2 GB and hours).
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, TypeAlias

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from bridgevbi.errors import ScenarioError, warn_input
from bridgevbi.road.features import feature_length

if TYPE_CHECKING:  # for the annotations only: the checks take built vehicles, never build them
    from bridgevbi.vehicles.kinematics import VehicleKinematics
    from bridgevbi.vehicles.model import VehicleModel

#: Per vehicle, its key and natural frequencies [Hz].
KeyedFrequencies: TypeAlias = Sequence[tuple[str, NDArray[np.float64]]]
#: Per vehicle, its key, kinematics and lane.
KeyedKinematics: TypeAlias = Sequence[tuple[str, "VehicleKinematics", int]]

#: Steps per period below which a warning is given (module docstring).
STEPS_PER_PERIOD_BRIDGE = 10


STEPS_PER_PERIOD_VEHICLE_BODY = 10


STEPS_PER_PERIOD_VEHICLE_HIGHEST = 4


STEPS_PER_FEATURE = 4


STEPS_ON_DECK = 10


#: Largest built-in beam (degrees of freedom of its dense eigen-problem).
MAX_BEAM_DOFS = 20_000


def machine_memory() -> float:
    """Physical memory of this machine [bytes] (inf where the OS does not say)."""
    try:
        return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return float("inf")


def _gb(n_bytes: float) -> str:
    return f"{n_bytes / 1e9:.3g} GB"


def check_beam_size(spans: Sequence[float], element_length: float, key: str = "bridge") -> None:
    """Refuse a built-in beam whose dense FE eigen-problem cannot be solved here.

    Two degrees of freedom (deflection, rotation) per node; each span gets at least 24
    elements no longer than ``element_length`` [m] (:func:`bridgevbi.bridge.beam.beam_mesh`).
    """
    n_el = sum(max(24, int(np.ceil(float(s) / float(element_length)))) for s in spans)
    n_dof = 2 * (n_el + 1)
    if n_dof > MAX_BEAM_DOFS:
        need = 2 * 8.0 * n_dof**2
        which = "element_length" if float(element_length) < 0.05 else "spans"
        raise ScenarioError(
            f"{key}.{which}",
            f"the beam would have {n_dof} degrees of freedom ({n_el} elements of at "
            f"most {float(element_length):g} m over {sum(map(float, spans)):g} m); its "
            f"dense stiffness and mass matrices need {_gb(need)} and the eigen-solve "
            f"hours; at most {MAX_BEAM_DOFS} are solved here (a longer element_length, "
            "or an imported modal_file for a long bridge)",
        )


def event_bytes(
    n_steps: int,
    n_modes: int,
    n_vehicles: int,
    n_contacts: int,
    n_dof: int,
    n_stations: int,
    store_vehicle: bool,
) -> float:
    """Memory of the time histories of one event [bytes], float64.

    Modal coordinates and their two derivatives (3 n_modes), vehicle front positions and
    velocities (2 V), contact forces and positions (2 n_contacts), the vehicle DOF histories
    when kept (3 n_dof), and six response histories per station (displacement, velocity,
    acceleration, moment, static displacement and moment), per step; the labelled Dataset
    copies them once more.
    """
    per_step = 3 * n_modes + 2 * n_vehicles + 2 * n_contacts + 6 * n_stations
    if store_vehicle:
        per_step += 3 * n_dof
    return 2.0 * 8.0 * float(n_steps) * per_step


def check_event_memory(n_bytes: float, n_steps: int, time_step: float, duration: float) -> None:
    """Refuse an event whose histories need more than half of this machine's memory."""
    limit = 0.5 * machine_memory()
    if n_bytes > limit:
        raise ScenarioError(
            "solver.time_step",
            f"the event needs about {_gb(n_bytes)} ({n_steps} steps of {time_step:g} s "
            f"over {duration:g} s), more than half of this machine's "
            f"{_gb(2 * limit)}; use a longer time_step, a shorter duration or "
            "approach, fewer modes or output.vehicle_response: false",
        )


def check_newmark_stability(
    beta: float, gamma: float, time_step: float, highest_frequency: float, what: str
) -> None:
    """Error when Newmark's method is unstable for the model's highest frequency.

    Parameters
    ----------
    beta, gamma : float
        Newmark parameters (γ ≥ 1/2 is checked by :class:`bridgevbi.solve.newmark.NewmarkParameters`).
    time_step : float
        Δt [s].
    highest_frequency : float
        Highest natural frequency of the model [Hz].
    what : str
        Where that frequency comes from, for the message.
    """
    if 2.0 * beta >= gamma:
        return  # unconditionally stable
    omega_crit = 1.0 / np.sqrt(gamma / 2.0 - beta)
    omega_dt = 2.0 * np.pi * highest_frequency * time_step
    if omega_dt > omega_crit:
        dt_max = omega_crit / (2.0 * np.pi * highest_frequency)
        raise ScenarioError(
            "solver.newmark.beta",
            f"beta = {beta:g} with gamma = {gamma:g} is stable only for "
            f"omega dt <= {omega_crit:.3g}; the highest frequency of the model, "
            f"{highest_frequency:.4g} Hz ({what}), needs time_step <= {dt_max:.3g} s, "
            f"got {time_step:g} s (beta >= gamma/2, e.g. 0.25, is stable for any step)",
        )


def check_time_resolution(
    time_step: float, bridge_frequency: float, vehicle_frequencies: KeyedFrequencies, time_step_given: bool
) -> None:
    """Warn when the time step is too coarse for the bridge's first mode or the vehicles.

    Parameters
    ----------
    time_step : float
        Δt [s].
    bridge_frequency : float
        First bridge frequency [Hz].
    vehicle_frequencies : list of (str, ndarray)
        Per vehicle, its key and natural frequencies [Hz] (empty for moving forces).
    time_step_given : bool
        The user gave the step; a default step is chosen to resolve these (no warning).
    """
    if not time_step_given:
        return
    steps = 1.0 / (bridge_frequency * time_step)
    if steps < STEPS_PER_PERIOD_BRIDGE:
        warn_input(
            "solver.time_step",
            f"{time_step:g} s gives {steps:.2g} steps per period of the first bridge mode "
            f"({bridge_frequency:.3g} Hz); at least {STEPS_PER_PERIOD_BRIDGE} are needed for "
            f"its peak (time_step <= {1 / (STEPS_PER_PERIOD_BRIDGE * bridge_frequency):.3g} s): "
            "the DAF may be underestimated",
        )
    # one warning per kind, for the vehicle that is worst resolved (a platoon of 100 would
    # otherwise give 100 lines)
    body = [(float(np.min(f)), key) for key, f in vehicle_frequencies if len(f)]
    highest = [(float(np.max(f)), key) for key, f in vehicle_frequencies if len(f)]
    if body:
        low, key = max(body)
        if 1.0 / (low * time_step) < STEPS_PER_PERIOD_VEHICLE_BODY:
            warn_input(
                "solver.time_step",
                f"{time_step:g} s gives {1 / (low * time_step):.2g} steps per period of the "
                f"lowest mode of {key} ({low:.3g} Hz); at least {STEPS_PER_PERIOD_VEHICLE_BODY} "
                "are needed for the vehicle's bounce",
            )
        high, key = max(highest)
        if 1.0 / (high * time_step) < STEPS_PER_PERIOD_VEHICLE_HIGHEST:
            warn_input(
                "solver.time_step",
                f"{time_step:g} s gives {1 / (high * time_step):.2g} steps per period of the "
                f"highest mode of {key} ({high:.3g} Hz, axle hop); at least "
                f"{STEPS_PER_PERIOD_VEHICLE_HIGHEST} are needed for the contact forces",
            )


def check_feature_crossing(
    features: Sequence[Mapping[str, Any]] | None,
    speeds: Sequence[float],
    time_step: float,
    key: str = "road.features",
) -> None:
    """Warn when the fastest vehicle crosses a road feature in fewer than 4 steps."""
    v = float(np.max(np.abs(speeds))) if len(speeds) else 0.0
    if v <= 0:
        return
    for j, feature in enumerate(features or []):
        length = feature_length(feature) if isinstance(feature, dict) else None
        if length is None or length <= 0:
            continue
        steps = length / (v * time_step)
        if steps < STEPS_PER_FEATURE:
            warn_input(
                f"{key}[{j}]",
                f"the {feature.get('kind')} ({length:g} m) is crossed at {v:.3g} m/s in "
                f"{steps:.2g} time steps; at least {STEPS_PER_FEATURE} are needed to feel it "
                f"(time_step <= {length / (STEPS_PER_FEATURE * v):.3g} s)",
            )


def check_deck_loaded(
    front_position: NDArray[np.float64],
    direction: NDArray[np.float64],
    lengths: NDArray[np.float64],
    deck_start: float,
    deck_end: float,
    time_step: float,
) -> None:
    """Error when no vehicle loads the deck, warnings for vehicles that do not or barely.

    Parameters
    ----------
    front_position : ndarray (n_steps, V)
        Front-axle positions at the time steps [m].
    direction : ndarray (V,)
        +1 or −1.
    lengths : ndarray (V,)
        Front to rear axle [m].
    deck_start, deck_end : float
        The deck [m].
    time_step : float
        Δt [s].
    """
    rear = front_position - direction[None, :] * lengths[None, :]
    low = np.minimum(front_position, rear)
    high = np.maximum(front_position, rear)
    on_deck = (high >= deck_start) & (low <= deck_end)  # at the time steps
    steps_on = on_deck.sum(axis=0)
    # overlap in continuous time: the swept interval of the whole run meets the deck
    swept = (high.max(axis=0) >= deck_start) & (low.min(axis=0) <= deck_end)
    duration = time_step * (front_position.shape[0] - 1)
    never: list[str] = []
    for i in range(front_position.shape[1]):
        key = f"vehicles[{i}]"
        if not swept[i]:
            x0 = float(front_position[0, i])
            toward = (deck_start - x0) * direction[i] > 0 or (deck_end - x0) * direction[i] > 0
            why = (
                "it drives away from it"
                if not toward
                else f"the {duration:g} s simulated end before it arrives"
            )
            never.append(f"{key} (front axle at {x0:g} m at t = 0, direction {int(direction[i]):+d}: {why})")
        elif steps_on[i] == 0:
            jump = (
                float(np.max(np.abs(np.diff(front_position[:, i])))) if front_position.shape[0] > 1 else 0.0
            )
            raise ScenarioError(
                "solver.time_step",
                f"{key} jumps the deck between two steps ({jump:.3g} m per step of "
                f"{time_step:g} s against a deck of {deck_end - deck_start:g} m); use a "
                "shorter time_step",
            )
        elif steps_on[i] < STEPS_ON_DECK:
            warn_input(
                "solver.time_step",
                f"{key} is on the deck at only {int(steps_on[i])} time step(s); at least "
                f"{STEPS_ON_DECK} are needed for its response (a shorter time_step)",
            )
    if len(never) == front_position.shape[1]:
        raise ScenarioError(
            "vehicles",
            f"no vehicle is on the deck [{deck_start:g}, {deck_end:g}] m "
            "during the simulated time: " + "; ".join(never),
        )
    for text in never:
        warn_input("vehicles", f"never on the deck [{deck_start:g}, {deck_end:g}] m: {text}")


def vehicle_frequencies(model: VehicleModel) -> NDArray[np.float64]:
    """Undamped natural frequencies of a vehicle on a rigid road [Hz] (none for forces)."""
    if model.n_dof == 0:
        return np.zeros(0)
    w2: NDArray[np.float64] = scipy.linalg.eigh(model.stiffness, model.mass, eigvals_only=True)
    return np.sqrt(np.clip(w2, 0.0, None)) / (2.0 * np.pi)


def highest_frequency(bridge_frequencies: ArrayLike, vehicle_freqs: KeyedFrequencies) -> tuple[float, str]:
    """The model's highest natural frequency [Hz] and where it comes from."""
    best, what = float(np.max(bridge_frequencies)), f"bridge mode {int(np.argmax(bridge_frequencies)) + 1}"
    for key, freqs in vehicle_freqs:
        if len(freqs) and float(np.max(freqs)) > best:
            best, what = float(np.max(freqs)), key
    return best, what


#: Usual ranges of the inputs a plausibility warning is given for (outside them the value
#: is probably in the wrong unit): flexural rigidity of bridge decks, from timber
#: footbridges (~1e8 N m²) to long-span box girders (~1e13); mass per length, from light
#: footbridges (~300 kg/m) to heavy multi-lane decks (~1e5); road vehicles, from a light
#: car (~8 kN) to a heavy permit load (~1500 kN); speeds up to 45 m/s (162 km/h); front to
#: rear axle up to 25.25 m (the longest combination of the European modular system).
PLAUSIBLE = {
    "flexural_rigidity": (1e7, 1e14, "N m^2"),
    "mass_per_length": (100.0, 2e5, "kg/m"),
    "gross_weight": (5e3, 1.5e6, "N"),
    "speed": (0.0, 45.0, "m/s"),
    "wheelbase": (0.5, 25.25, "m"),
}


def _outside(name: str, values: ArrayLike) -> float | None:
    low, high, _ = PLAUSIBLE[name]
    for v in np.atleast_1d(np.asarray(values, dtype=float)):
        if not low <= v <= high:
            return float(v)
    return None


def check_beam_plausibility(spec: Mapping[str, Any], key: str = "bridge") -> None:
    """Warn about a built-in beam's EI or mass per length outside the usual range."""
    for name in ("flexural_rigidity", "mass_per_length"):
        if name in spec:
            bad = _outside(name, spec[name])
            if bad is not None:
                low, high, unit = PLAUSIBLE[name]
                warn_input(
                    f"{key}.{name}",
                    f"{bad:g} {unit} is outside the usual range for bridge "
                    f"decks [{low:g}, {high:g}] {unit}; check the unit",
                )


def check_vehicle_plausibility(models: Sequence[VehicleModel], kinematics: KeyedKinematics) -> None:
    """Warn about gross weights, wheelbases and speeds outside the usual range.

    Parameters
    ----------
    models : list of VehicleModel
    kinematics : list of (key, VehicleKinematics, lane)
    """
    for model, (key, kin, _) in zip(models, kinematics):
        weight = float(np.sum(model.static_contact_force))
        if _outside("gross_weight", weight) is not None:
            low, high, _ = PLAUSIBLE["gross_weight"]
            warn_input(
                f"{key}.parameters",
                f"the gross weight is {weight / 1e3:.4g} kN, outside the usual "
                f"range of road vehicles [{low / 1e3:g}, {high / 1e3:g}] kN",
            )
        if model.n_contacts > 1 and _outside("wheelbase", model.length) is not None:
            low, high, _ = PLAUSIBLE["wheelbase"]
            warn_input(
                f"{key}.parameters",
                f"the front to rear axle distance is {model.length:g} m, "
                f"outside the usual range of road vehicles [{low:g}, {high:g}] m",
            )
        if kin.trajectory_time is None and _outside("speed", kin.speed) is not None:
            warn_input(
                f"{key}.speed",
                f"{kin.speed:g} m/s ({3.6 * kin.speed:.4g} km/h) is above "
                f"{PLAUSIBLE['speed'][1]:g} m/s; speeds are in m/s (km/h / 3.6)",
            )


def check_vehicles_apart(
    models: Sequence[VehicleModel], kinematics: KeyedKinematics, road_start: float, road_end: float
) -> None:
    """Warn about two vehicles in one lane that overlap at t = 0 on the simulated road
    [``road_start``, ``road_end``] [m] (they would drive through each other). Vehicles not
    yet on it are not simulated, and a traffic stream keeps vehicles apart near the deck
    only (its no-overlap zone), so overlaps further out are no concern.

    Parameters
    ----------
    models : list of VehicleModel
    kinematics : list of (key, VehicleKinematics, lane)
    road_start, road_end : float
        The simulated road: the deck and its approaches [m].
    """
    spans: list[tuple[int, float, float, str]] = []
    for model, (key, kin, lane) in zip(models, kinematics):
        front = float(kin.evaluate(np.zeros(1))[0][0])
        rear = front - kin.direction * model.length
        low, high = min(front, rear), max(front, rear)
        if high >= road_start and low <= road_end:
            spans.append((lane, low, high, key))
    spans.sort()
    for (lane_a, lo_a, hi_a, key_a), (lane_b, lo_b, hi_b, key_b) in itertools.pairwise(spans):
        if lane_a == lane_b and lo_b <= hi_a:
            warn_input(
                key_b,
                f"overlaps {key_a} in lane {lane_a} at t = 0 ([{lo_a:g}, {hi_a:g}] m and "
                f"[{lo_b:g}, {hi_b:g}] m, front to rear axle): two vehicles in one place",
            )
