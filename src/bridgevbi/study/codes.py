r"""Dynamic amplification provisions of four design codes, for the ``code_comparison`` table.

A study's simulated characteristic DAF (the ratio of the peak dynamic to the peak static
response, see :mod:`bridgevbi.simulation`) can be printed beside what the design codes
allow for dynamics.  Every function here returns a *dynamic amplification factor*
:math:`1 + \text{allowance}` (dimensionless), takes SI inputs (frequencies [Hz], lengths
[m]) and raises :class:`~bridgevbi.errors.ScenarioError` (a :class:`ValueError`) naming the
argument for an invalid one.  The functions of the fundamental frequency accept arrays.

The codes do not define their allowances in the same way, so a comparison has to be read
with care.  Each provision applies to a particular design load model.  It is calibrated
for design or for fatigue, with its own pavement and vehicle assumptions.  None of them is
a statistical prediction of the DAF of one bridge under real traffic.  A ratio
``simulated / code`` below 1 means that the code's allowance covers the simulated
characteristic value.

AASHTO LRFD Bridge Design Specifications, Art. 3.6.2.1, Table 3.6.2.1-1
    Dynamic load allowance :math:`IM`; the static effects of the design truck or the
    design tandem (not of the centrifugal and braking forces) are multiplied by
    :math:`1 + IM/100` with

    ================================================  =========
    component and limit state                          IM
    ================================================  =========
    deck joints, all limit states                     75 %
    all other components, fatigue and fracture        15 %
    all other components, all other limit states      33 %
    ================================================  =========

    IM is **not** applied to the design lane load, nor to pedestrian loads (Art. 3.6.2.1).
    The HL-93 live-load effect is *truck (or tandem) × (1 + IM) + lane*, so the implied
    amplification of the total live-load effect is smaller than 1.33.  Art. 3.6.2.2
    (buried components, e.g. culverts) reduces it with the depth of earth cover
    :math:`D_E` [ft] as :math:`IM = 33\,(1 - 0.125\,D_E) \ge 0\ \%`; this is implemented
    with the depth converted from metres.  Art. 3.6.2.3 (wood components, 50 % of the
    table) is not implemented.  The values do not depend on span or frequency.

Eurocode 1, EN 1991-2:2003 (traffic loads on bridges)
    The characteristic values of the road-traffic load models LM1 and LM2 *include* the
    dynamic amplification (LM1: 4.3.2; LM2: 4.3.3, whose axle load is "400 kN, dynamic
    amplification included").  No separate factor is applied to them, and the code text gives no
    formula for the amplification built into them.  The background studies of the load
    models (Bruls, Calgaro, Mathieu & Prat 1996; Sedlacek et al. 2008, JRC background
    document to EN 1991-2) derived LM1 from simulated traffic with dynamic amplification
    factors that depend on the span, the number of lanes and the load effect (largest for
    short spans, tending to 1 at long spans).  Those factors are published only as figures.
    We found no formula for them that we could check, so this module does **not** implement
    them.  LM1 and LM2 apply to loaded lengths up to 200 m (4.1(1)).  The module implements
    the two explicit dynamic factors of EN 1991-2 instead; both are fatigue factors:

    * 4.6.1(6), eq. (4.7), Figure 4.7: near an expansion joint, an additional factor
      :math:`\Delta\varphi_\mathrm{fat} = 1.30\,(1 - D/26) \ge 1`, with :math:`D` [m] the
      distance of the cross-section from the joint.  It is 1.30 at the joint and 1 from
      :math:`D = 6` m on.  The fatigue load models FLM1–FLM4 already include the
      amplification for a pavement of good quality, so away from joints they get no factor.
    * Annex B (informative), fatigue assessment with recorded traffic (also used by FLM5,
      4.6.6): the recorded axle loads are multiplied by
      :math:`\varphi_\mathrm{fat} = 1.2` for a surface of good roughness or 1.4 for one of
      medium roughness, and by :math:`\Delta\varphi_\mathrm{fat}` near expansion joints.
      ENV 1992-2, Annex 106, quotes the same 1.2 "damage equivalent impact factor".

    :func:`eurocode_daf` returns :math:`\varphi_\mathrm{fat}\,\Delta\varphi_\mathrm{fat}`.
    This is a damage-equivalent factor (it gives the same fatigue damage as the dynamic
    loads), not an extreme value.  The code does not map "good" and "medium" roughness onto
    ISO 8608 classes.

Chinese JTG D60-2015 (General specifications for design of highway bridges and culverts), 4.3.2
    Impact coefficient :math:`\mu` applied to the vehicle load (lane and vehicle models):

    .. math::

        \mu = \begin{cases}
            0.05 & f < 1.5\ \mathrm{Hz} \\
            0.1767 \ln f - 0.0157 & 1.5 \le f \le 14\ \mathrm{Hz} \\
            0.45 & f > 14\ \mathrm{Hz}
        \end{cases}

    with :math:`f` [Hz] the fundamental frequency of the structure; the same rule was in
    JTG D60-2004, 4.3.2.  The branches meet only to within the rounding of the
    coefficients.  At 1.5 Hz the logarithm gives :math:`\mu = 0.05595`, a jump of
    +0.0059 over 0.05; at 14 Hz it gives 0.45062, a jump of +0.0006 over 0.45.
    The fundamental frequency of a simply supported span may be taken as
    :math:`f = \frac{\pi}{2L^2}\sqrt{EI_c/m_c}` (see
    :func:`simply_supported_fundamental_frequency`).  For continuous beams the code uses
    the first flexural frequency for positive moments and shears, and the second for
    negative moments; pass the appropriate frequency from the study's modal model.  The
    code also sets a fixed 0.3 for local loading of decks and cantilever slabs, and
    applies no impact to arches, culverts and gravity piers with at least 500 mm of fill.
    These rules are not implemented here.

Ontario Highway Bridge Design Code (OHBDC), 2nd edition 1983, and CSA S6 (CHBDC)
    The OHBDC 1983 gave the dynamic load allowance (DLA) of the OHBD truck as a function of
    the first flexural frequency :math:`f` [Hz] of the bridge (Billing 1984; Billing &
    Green 1984).  The curve is highest where bridge frequencies coincide with the
    body-bounce frequencies of trucks.  It is implemented as the piecewise-linear curve
    through :data:`OHBDC_1983_DLA_POINTS`:

    ============  ===========================================
    f [Hz]        DLA
    ============  ===========================================
    ≤ 1.0         0.20
    1.0 – 2.5     linear, 0.20 → 0.40
    2.5 – 4.5     0.40
    4.5 – 6.0     linear, 0.40 → 0.20
    ≥ 6.0         0.20
    ============  ===========================================

    **Uncertain.**  These breakpoints are the form the secondary literature usually quotes:
    0.4 between 2.5 and 4.5 Hz, 0.2 below 1 Hz and above 6 Hz, linear in between.  We could
    not check them against the code's own figure.  Some summaries give a different
    high-frequency value (e.g. 0.25), and the 1979 first edition differed.  The
    breakpoints are a module constant, so a user with the code text can replace them.

    From the 3rd edition (1991) the OHBDC, and after it the Canadian Highway Bridge Design
    Code CSA S6 (2000 onwards), Clause 3.8.4.5, give the DLA of the CL-W truck by the
    number of axles considered.  It is 0.40 where only one axle is used, 0.30 for two
    axles and 0.25 for three or more (:func:`chbdc_daf`).  Deck joints get 0.50.  In
    S6, axles 1 to 3 of the CL-W truck count like two axles, because axle 1 is light;
    that refinement is left to the caller.  Buried structures have a DLA that falls with
    the depth of cover, which is not implemented.

References
----------
AASHTO (2020). *LRFD Bridge Design Specifications*, 9th ed., Art. 3.6.2.
CEN (2003). EN 1991-2:2003 *Eurocode 1: Actions on structures — Part 2: Traffic loads on
bridges*, 4.3, 4.6.1(6), Annex B.
Ministry of Transport of the PRC (2015). JTG D60-2015 *General Specifications for Design
of Highway Bridges and Culverts*, 4.3.2.
Ontario Ministry of Transportation and Communications (1983). *Ontario Highway Bridge
Design Code*, 2nd ed.
CSA Group (2019). CSA S6:19 *Canadian Highway Bridge Design Code*, Clause 3.8.4.5.
Billing, J. R. (1984). Dynamic loading and testing of bridges in Ontario. *Can. J. Civ.
Eng.* 11(4), 833–843.
Bruls, A., Calgaro, J.-A., Mathieu, H., Prat, M. (1996). ENV 1991 Part 3: The main models
of traffic loads on road bridges — background studies. IABSE Colloquium, Delft.
Paultre, P., Chaallal, O., Proulx, J. (1992). Bridge dynamics and dynamic amplification
factors — a review of analytical and experimental findings. *Can. J. Civ. Eng.* 19,
260–278.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from bridgevbi.errors import ScenarioError

__all__ = [
    "CODE_PROVISIONS",
    "OHBDC_1983_DLA_POINTS",
    "CodeProvision",
    "aashto_lrfd_daf",
    "chbdc_daf",
    "code_comparison_rows",
    "eurocode_daf",
    "eurocode_expansion_joint_factor",
    "jtg_d60_daf",
    "ontario_daf",
    "simply_supported_fundamental_frequency",
]

_FOOT = 0.3048  # [m]

#: (first flexural frequency [Hz], DLA [-]) breakpoints of the OHBDC 1983 curve; linear
#: between them and constant outside.  See the module docstring for their uncertainty.
OHBDC_1983_DLA_POINTS = ((1.0, 0.20), (2.5, 0.40), (4.5, 0.40), (6.0, 0.20))

_AASHTO_LIMIT_STATES = {
    "strength": "other",
    "service": "other",
    "extreme_event": "other",
    "fatigue": "fatigue",
    "fracture": "fatigue",
    "fatigue_and_fracture": "fatigue",
}
_AASHTO_IM = {
    ("deck_joint", "fatigue"): 75.0,
    ("deck_joint", "other"): 75.0,
    ("other", "fatigue"): 15.0,
    ("other", "other"): 33.0,
}
_EUROCODE_PHI_FAT = {"good": 1.2, "medium": 1.4}
_CHBDC_DLA = {1: 0.40, 2: 0.30, 3: 0.25}
_CHBDC_DECK_JOINT_DLA = 0.50


# --------------------------------------------------------------------------- validation


def _positive(value, key: str):
    """Float array of finite, strictly positive values; 0-d input stays 0-d."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError(key, f"expected a positive finite number, got {value!r}") from None
    if arr.size == 0 or not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ScenarioError(key, f"expected positive finite numbers, got {np.ravel(arr).tolist()}")
    return arr


def _non_negative(value, key: str):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError(key, f"expected a non-negative finite number [m], got {value!r}") from None
    if arr.size == 0 or not np.all(np.isfinite(arr)) or np.any(arr < 0.0):
        raise ScenarioError(key, f"expected non-negative finite numbers [m], got {np.ravel(arr).tolist()}")
    return arr


def _out(arr: np.ndarray):
    """A Python float for 0-d results, the array otherwise."""
    return float(arr) if arr.ndim == 0 else arr


def _choice(value, key: str, options) -> str:
    text = str(value).strip().lower().replace(" ", "_").replace("-", "_")
    if text not in options:
        raise ScenarioError(key, f"expected one of {sorted(options)}, got {value!r}")
    return text


def _axle_count(n_axles, key: str = "n_axles") -> int:
    if isinstance(n_axles, bool) or not isinstance(n_axles, (int, np.integer)):
        if isinstance(n_axles, (float, np.floating)) and float(n_axles).is_integer():
            n_axles = int(n_axles)
        else:
            raise ScenarioError(key, f"expected a whole number of axles >= 1, got {n_axles!r}")
    if n_axles < 1:
        raise ScenarioError(key, f"expected a whole number of axles >= 1, got {n_axles!r}")
    return int(n_axles)


# --------------------------------------------------------------------------- provisions


def aashto_lrfd_daf(
    limit_state: str = "strength", component: str = "other", burial_depth: float | None = None
) -> float:
    """AASHTO LRFD dynamic load allowance as a factor 1 + IM/100 (Art. 3.6.2).

    Parameters
    ----------
    limit_state : {"strength", "service", "extreme_event", "fatigue", "fracture"}
        Limit state; fatigue and fracture take IM = 15 %, all others 33 %.
    component : {"other", "deck_joint"}
        Deck joints take IM = 75 % for all limit states (Table 3.6.2.1-1).
    burial_depth : float, optional
        Minimum depth of earth cover D_E [m] of a buried component (Art. 3.6.2.2):
        IM = 33 (1 - 0.125 D_E[ft]) >= 0 %, with D_E converted to feet.  Not combinable
        with ``component="deck_joint"``.

    Returns
    -------
    float
        1 + IM/100 [-], e.g. 1.33, 1.15, 1.75.  IM applies to the design truck or
        tandem only, never to the design lane load or to pedestrian loads.
    """
    state = _choice(limit_state, "limit_state", _AASHTO_LIMIT_STATES)
    comp = _choice(component, "component", {"other", "deck_joint"})
    if burial_depth is not None:
        if comp == "deck_joint":
            raise ScenarioError("burial_depth", "a buried component has no deck joint")
        depth_ft = float(_non_negative(burial_depth, "burial_depth")) / _FOOT
        return 1.0 + max(0.0, 33.0 * (1.0 - 0.125 * depth_ft)) / 100.0
    return 1.0 + _AASHTO_IM[(comp, _AASHTO_LIMIT_STATES[state])] / 100.0


def eurocode_expansion_joint_factor(distance_to_expansion_joint):
    r"""EN 1991-2 additional fatigue amplification near an expansion joint, 4.6.1(6).

    :math:`\Delta\varphi_\mathrm{fat} = \max\{1,\ 1.30\,(1 - D/26)\}` (eq. 4.7, Fig. 4.7):
    1.30 at the joint, decreasing linearly to 1 at D = 6 m.

    Parameters
    ----------
    distance_to_expansion_joint : float or array_like
        Distance D [m] >= 0 of the cross-section from the expansion joint.

    Returns
    -------
    float or ndarray
        Δφ_fat [-].
    """
    d = _non_negative(distance_to_expansion_joint, "distance_to_expansion_joint")
    return _out(np.maximum(1.0, 1.30 * (1.0 - d / 26.0)))


def eurocode_daf(roughness: str = "good", distance_to_expansion_joint=None):
    r"""EN 1991-2 explicit dynamic factor for fatigue with recorded traffic, Annex B.

    :math:`\varphi_\mathrm{fat}\,\Delta\varphi_\mathrm{fat}` with
    :math:`\varphi_\mathrm{fat}` = 1.2 (surface of good roughness) or 1.4 (medium
    roughness) from Annex B, and :math:`\Delta\varphi_\mathrm{fat}` from 4.6.1(6) when a
    distance to an expansion joint is given (otherwise 1).

    This is a damage-equivalent factor.  It is *not* the amplification built into the
    LM1/LM2 characteristic values: EN 1991-2 includes that in the loads and gives no
    formula for it, and it is not implemented (see the module docstring).

    Parameters
    ----------
    roughness : {"good", "medium"}
        Pavement surface class of Annex B.
    distance_to_expansion_joint : float or array_like, optional
        Distance D [m] >= 0 of the cross-section from an expansion joint.

    Returns
    -------
    float or ndarray
        Dynamic factor [-]: 1.2 or 1.4 away from joints, up to 1.56 or 1.82 at a joint.
    """
    phi = _EUROCODE_PHI_FAT[_choice(roughness, "roughness", _EUROCODE_PHI_FAT)]
    if distance_to_expansion_joint is None:
        return phi
    return _out(phi * np.asarray(eurocode_expansion_joint_factor(distance_to_expansion_joint)))


def jtg_d60_daf(fundamental_frequency):
    r"""Chinese JTG D60-2015 impact factor 1 + μ, clause 4.3.2.

    :math:`\mu = 0.05` for f < 1.5 Hz, :math:`0.1767\ln f - 0.0157` for
    1.5 <= f <= 14 Hz, and 0.45 for f > 14 Hz.

    Parameters
    ----------
    fundamental_frequency : float or array_like
        Fundamental frequency f [Hz] > 0 of the structure.  For continuous beams the
        code uses the first flexural frequency for positive moments and shears, and the
        second for negative moments.

    Returns
    -------
    float or ndarray
        1 + μ [-], between 1.05 and 1.45.  The branches meet only within the rounding of
        the coefficients: 1.0559 at 1.5 Hz (against 1.05 just below) and 1.4506 at 14 Hz
        (against 1.45 just above).
    """
    f = _positive(fundamental_frequency, "fundamental_frequency")
    mu = np.where(f < 1.5, 0.05, np.where(f > 14.0, 0.45, 0.1767 * np.log(np.clip(f, 1.5, 14.0)) - 0.0157))
    return _out(1.0 + mu)


def chbdc_daf(n_axles, deck_joint: bool = False) -> float:
    """CSA S6 (CHBDC) dynamic load allowance of the CL-W truck as 1 + DLA, Clause 3.8.4.5.

    Parameters
    ----------
    n_axles : int
        Number of truck axles considered in the load effect (>= 1): DLA = 0.40 for one,
        0.30 for two, 0.25 for three or more.  (S6 counts axles 1 to 3 of the CL-W truck
        like two axles; pass 2 for that case.)
    deck_joint : bool
        Deck joints take DLA = 0.50 whatever the number of axles.

    Returns
    -------
    float
        1 + DLA [-]: 1.40, 1.30, 1.25, or 1.50 for deck joints.
    """
    n = _axle_count(n_axles)
    if deck_joint:
        return 1.0 + _CHBDC_DECK_JOINT_DLA
    return 1.0 + _CHBDC_DLA[min(n, 3)]


def ontario_daf(fundamental_frequency, n_axles=None):
    """Ontario Highway Bridge Design Code dynamic load allowance as 1 + DLA.

    Without ``n_axles``: the OHBDC 1983 (2nd ed.) curve of the first flexural frequency,
    piecewise linear through :data:`OHBDC_1983_DLA_POINTS` (0.20 up to 1 Hz, 0.40 from
    2.5 to 4.5 Hz, 0.20 from 6 Hz; these breakpoints are uncertain, see the module
    docstring).  With ``n_axles``: the axle-count rule of the OHBDC 1991 (3rd ed.), which
    CSA S6 kept (:func:`chbdc_daf`).  The frequency is then only validated.

    Parameters
    ----------
    fundamental_frequency : float or array_like
        First flexural frequency f [Hz] > 0 of the bridge.
    n_axles : int, optional
        Number of truck axles considered in the load effect.

    Returns
    -------
    float or ndarray
        1 + DLA [-], with the shape of ``fundamental_frequency``.
    """
    f = _positive(fundamental_frequency, "fundamental_frequency")
    if n_axles is not None:
        return _out(np.full(f.shape, chbdc_daf(n_axles)))
    fx, dla = (np.array(v, dtype=float) for v in zip(*OHBDC_1983_DLA_POINTS))
    return _out(1.0 + np.interp(f, fx, dla))


def simply_supported_fundamental_frequency(span, flexural_rigidity, mass_per_length):
    r"""First flexural frequency of a simply supported Euler–Bernoulli beam.

    :math:`f_1 = \dfrac{\pi}{2L^2}\sqrt{\dfrac{EI}{m}}` (also JTG D60-2015, commentary
    to 4.3.2, for simply supported spans).

    Parameters
    ----------
    span : float or array_like
        Span length L [m] > 0.
    flexural_rigidity : float or array_like
        EI [N m²] > 0.
    mass_per_length : float or array_like
        m [kg/m] > 0.

    Returns
    -------
    float or ndarray
        f_1 [Hz].
    """
    L = _positive(span, "span")
    ei = _positive(flexural_rigidity, "flexural_rigidity")
    m = _positive(mass_per_length, "mass_per_length")
    return _out(np.pi / (2.0 * L**2) * np.sqrt(ei / m))


# --------------------------------------------------------------------------- comparison table


class CodeProvision(NamedTuple):
    """One row source of the comparison table.

    ``function`` is called with the keyword arguments ``fundamental_frequency`` [Hz],
    ``n_axles`` and ``roughness`` and uses those it needs; ``formula`` and ``source`` are
    the text printed in the table.
    """

    function: Callable[..., float]
    formula: str
    source: str


CODE_PROVISIONS: dict[str, CodeProvision] = {
    "AASHTO LRFD": CodeProvision(
        lambda **_: aashto_lrfd_daf("strength"),
        "1 + IM, IM = 33 % (all limit states but fatigue; design truck/tandem only, not lane load)",
        "AASHTO LRFD Bridge Design Specifications, Art. 3.6.2.1, Table 3.6.2.1-1",
    ),
    "AASHTO LRFD (fatigue)": CodeProvision(
        lambda **_: aashto_lrfd_daf("fatigue"),
        "1 + IM, IM = 15 % (fatigue and fracture limit state)",
        "AASHTO LRFD Bridge Design Specifications, Art. 3.6.2.1, Table 3.6.2.1-1",
    ),
    "Eurocode EN 1991-2": CodeProvision(
        lambda roughness="good", **_: eurocode_daf(roughness),
        "phi_fat = 1.2 (good surface) or 1.4 (medium), fatigue, recorded traffic; "
        "LM1/LM2 include their amplification implicitly (no formula)",
        "EN 1991-2:2003, Annex B; 4.6.1(6) adds 1.30(1 - D/26) >= 1 near joints",
    ),
    "JTG D60-2015": CodeProvision(
        lambda fundamental_frequency, **_: jtg_d60_daf(fundamental_frequency),
        "1 + mu, mu = 0.05 (f < 1.5 Hz), 0.1767 ln f - 0.0157 (1.5-14 Hz), 0.45 (f > 14 Hz)",
        "JTG D60-2015 General Specifications for Design of Highway Bridges and Culverts, 4.3.2",
    ),
    "OHBDC 1983": CodeProvision(
        lambda fundamental_frequency, **_: ontario_daf(fundamental_frequency),
        "1 + DLA(f): 0.20 (f <= 1 Hz), linear to 0.40 (2.5-4.5 Hz), linear to 0.20 (f >= 6 Hz); "
        "breakpoints from secondary sources",
        "Ontario Highway Bridge Design Code, 2nd ed. (1983); Billing (1984)",
    ),
    "CSA S6 (CHBDC)": CodeProvision(
        lambda n_axles=3, **_: chbdc_daf(n_axles),
        "1 + DLA, DLA = 0.40 (1 axle), 0.30 (2 axles), 0.25 (3 or more axles)",
        "CSA S6 Canadian Highway Bridge Design Code, Clause 3.8.4.5 (as OHBDC 1991)",
    ),
}


def code_comparison_rows(
    fundamental_frequency, simulated_characteristic_daf, n_axles=3, roughness: str = "good", provisions=None
) -> list[dict]:
    """Rows of the ``code_comparison`` table: each code's DAF beside the simulated one.

    Parameters
    ----------
    fundamental_frequency : float
        First flexural frequency f [Hz] > 0 of the bridge (from its modal model).
    simulated_characteristic_daf : float
        The study's characteristic DAF [-] (> 0) for this bridge and response.
    n_axles : int
        Number of axles for the axle-count rule of CSA S6 (default 3: a whole truck).
    roughness : {"good", "medium"}
        Surface class for the Eurocode Annex B factor.
    provisions : sequence of str, optional
        Keys of :data:`CODE_PROVISIONS` to include, in that order (default: all).

    Returns
    -------
    list of dict
        One dict per provision with the keys ``code``, ``formula``, ``source``,
        ``inputs`` (the values used, as text), ``code_daf`` [-], ``simulated_daf`` [-] and
        ``ratio`` = simulated_daf / code_daf (< 1: the code's allowance covers the
        simulated value).
    """
    f = _positive(fundamental_frequency, "fundamental_frequency")
    if f.ndim != 0:
        raise ScenarioError("fundamental_frequency", "expected one frequency [Hz]")
    sim = _positive(simulated_characteristic_daf, "simulated_characteristic_daf")
    if sim.ndim != 0:
        raise ScenarioError("simulated_characteristic_daf", "expected one value")
    f, sim = float(f), float(sim)
    n = _axle_count(n_axles)
    rough = _choice(roughness, "roughness", _EUROCODE_PHI_FAT)
    names = list(CODE_PROVISIONS) if provisions is None else list(provisions)
    for name in names:
        if name not in CODE_PROVISIONS:
            raise ScenarioError(
                "provisions", f"unknown provision {name!r}; expected some of {list(CODE_PROVISIONS)}"
            )
    inputs = {
        "AASHTO LRFD": "strength/service limit states",
        "AASHTO LRFD (fatigue)": "fatigue limit state",
        "Eurocode EN 1991-2": f"{rough} surface, away from joints",
        "JTG D60-2015": f"f = {f:.3g} Hz",
        "OHBDC 1983": f"f = {f:.3g} Hz",
        "CSA S6 (CHBDC)": f"{n} axle{'s' if n != 1 else ''}",
    }
    rows = []
    for name in names:
        provision = CODE_PROVISIONS[name]
        value = float(provision.function(fundamental_frequency=f, n_axles=n, roughness=rough))
        rows.append(
            {
                "code": name,
                "formula": provision.formula,
                "source": provision.source,
                "inputs": inputs.get(name, ""),
                "code_daf": value,
                "simulated_daf": sim,
                "ratio": sim / value if math.isfinite(value) and value > 0 else float("nan"),
            }
        )
    return rows
