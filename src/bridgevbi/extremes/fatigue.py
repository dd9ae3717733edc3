"""Fatigue damage of a stress history: rainflow counting, the S–N curves of EN 1993-1-9
and Miner's rule, and the dynamic fatigue factor (issue 12 §4).

Cycles.  A stress history σ(t) [Pa] is reduced to its turning points and counted by the
rainflow method of ASTM E1049-85 (§5.4.4), with the maintained ``rainflow`` package
(environment.md): each cycle, or half cycle, has a range Δσ.

S–N curve.  EN 1993-1-9:2005, Fig. 7.1, for direct stress ranges of detail category
Δσ_C [MPa] (the range a detail survives 2·10⁶ times):

    N = 2·10⁶ (Δσ_C / Δσ)³          Δσ ≥ Δσ_D = (2/5)^(1/3) Δσ_C        (constant-amplitude limit, 5·10⁶)
    N = 5·10⁶ (Δσ_D / Δσ)⁵          Δσ_L ≤ Δσ < Δσ_D,  Δσ_L = (5/100)^(1/5) Δσ_D   (cut-off, 10⁸)
    N = ∞                            Δσ < Δσ_L                                              (1)

with the partial factors γ_Ff on the stress ranges and γ_Mf on the resistance
(EN 1993-1-9 §3 and Table 3.1: γ_Mf from 1.0 to 1.35 by assessment method and
consequence; 1.0 here by default, the characteristic curve).

Damage.  Miner's rule, D = Σ n_i / N_i (EN 1993-1-9 Annex A).  The dynamic fatigue
factor of a traffic event is the damage of its dynamic stress history over that of the
static one, DFF = D_dyn / D_stat: how much the vehicle–bridge interaction shortens the
fatigue life against a static influence-line analysis (the DAF of fatigue; it exceeds
DAF^m where the dynamics add cycles of their own).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
import rainflow
from numpy.typing import ArrayLike, NDArray

from bridgevbi._jit import JIT as _JIT

FloatArray = NDArray[np.float64]

#: EN 1993-1-9 Table 8.1–8.10 detail categories Δσ_C [MPa] (direct stress).
DETAIL_CATEGORIES = (160, 140, 125, 112, 100, 90, 80, 71, 63, 56, 50, 45, 40, 36)


@dataclass(frozen=True)
class SNCurve:
    """The EN 1993-1-9 S–N curve of a detail category (eq. 1).

    Attributes
    ----------
    detail_category : float
        Δσ_C [MPa], the range for 2·10⁶ cycles.
    gamma_mf, gamma_ff : float
        Partial factors on the resistance and on the stress ranges [-].
    """

    detail_category: float
    gamma_mf: float = 1.0
    gamma_ff: float = 1.0

    def __post_init__(self) -> None:
        if not (self.detail_category > 0 and self.gamma_mf > 0 and self.gamma_ff > 0):
            raise ValueError(
                f"detail_category and the partial factors must be positive, got "
                f"{self.detail_category}, {self.gamma_mf}, {self.gamma_ff}"
            )

    @property
    def constant_amplitude_limit(self) -> float:
        """Δσ_D [MPa] = (2/5)^(1/3) Δσ_C / γ_Mf."""
        return (2.0 / 5.0) ** (1.0 / 3.0) * self.detail_category / self.gamma_mf

    @property
    def cut_off_limit(self) -> float:
        """Δσ_L [MPa] = (5/100)^(1/5) Δσ_D."""
        return (5.0 / 100.0) ** (1.0 / 5.0) * self.constant_amplitude_limit

    def cycles_to_failure(self, stress_range: ArrayLike) -> FloatArray:
        """N(Δσ) of eq. (1) for stress ranges [MPa] (γ_Ff applied); inf below the cut-off."""
        ds = self.gamma_ff * np.abs(np.asarray(stress_range, float))
        c = self.detail_category / self.gamma_mf
        d, cut = self.constant_amplitude_limit, self.cut_off_limit
        with np.errstate(divide="ignore"):
            high = 2e6 * (c / ds) ** 3
            low = 5e6 * (d / ds) ** 5
        return np.where(ds >= d, high, np.where(ds >= cut, low, np.inf))


def turning_points(history: ArrayLike) -> FloatArray:
    """The history's peaks and valleys with its two ends, NaN samples dropped: what the
    rainflow count depends on (ASTM E1049-85 §3.1.5 counts reversals only).  Vectorised,
    so that a day of a static history (millions of samples, mostly an empty deck) reaches
    the counting loop as the few points it needs."""
    x = np.asarray(history, float).ravel()
    x = x[np.isfinite(x)]
    if x.size < 3:
        return x
    out = np.empty(x.size)
    return out[: _turning_points(x, out)].copy()


@numba.njit(**_JIT)
def _turning_points(x: FloatArray, out: FloatArray) -> int:
    """The first point, every change of slope sign (a plateau counts once, at its start)
    and the last point of ``x`` into ``out``; returns their number.  One pass: a day's
    static history is millions of samples."""
    n = 0
    out[n] = x[0]
    n += 1
    slope = 0.0
    last = x[0]
    for i in range(1, x.size):
        d = x[i] - last
        if d == 0.0:
            continue
        s = 1.0 if d > 0.0 else -1.0
        if slope != 0.0 and s != slope:
            out[n] = last
            n += 1
        slope = s
        last = x[i]
    if last != out[n - 1] or n == 1:
        out[n] = last
        n += 1
    return n


def damage_along(history: ArrayLike, curve: SNCurve, scale: ArrayLike = 1.0, axis: int = 0) -> FloatArray:
    """Miner's damage of each history along ``axis`` of an array (e.g. (time, station)
    moments with ``scale`` per station, broadcast against the other axes)."""
    x = np.moveaxis(np.asarray(history, float), axis, -1)
    factors = np.broadcast_to(np.asarray(scale, float), x.shape[:-1])
    out = np.zeros(x.shape[:-1])
    for idx in np.ndindex(out.shape):
        out[idx] = miner_damage(x[idx], curve, float(factors[idx]))
    return out


def rainflow_cycles(history: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Rainflow cycles of a history (ASTM E1049-85 §5.4.4): ranges and counts (1 a full
    cycle, 0.5 a half cycle), in the history's unit.  NaN samples (steps the event did not
    simulate) are dropped."""
    x = turning_points(history)
    if x.size < 2 or (x.size == 2 and x[0] == x[1]):
        return np.zeros(0), np.zeros(0)
    if x.size == 2:  # one range, a half cycle (the package needs a third point to see it)
        return np.array([abs(x[1] - x[0])]), np.array([0.5])
    pairs = rainflow.count_cycles(x)
    if not pairs:
        return np.zeros(0), np.zeros(0)
    ranges, counts = zip(*pairs)
    return np.asarray(ranges, float), np.asarray(counts, float)


def miner_damage(history: ArrayLike, curve: SNCurve, scale: float = 1.0) -> float:
    """Miner's damage D = Σ n_i / N_i of a stress history.

    Parameters
    ----------
    history : array
        The history, in any unit that ``scale`` turns into MPa (a bending moment [N m]
        with scale = 1 / (W · 10⁶) for an elastic section modulus W [m³]).
    curve : SNCurve
    scale : float
        Factor from the history's unit to MPa.
    """
    ranges, counts = rainflow_cycles(history)
    if ranges.size == 0:
        return 0.0
    return float(np.sum(counts / curve.cycles_to_failure(scale * ranges)))


def dynamic_fatigue_factor(
    dynamic: ArrayLike, static: ArrayLike, curve: SNCurve, scale: float = 1.0
) -> float:
    """D_dyn / D_stat of an event's dynamic and static histories (NaN without static damage)."""
    d_static = miner_damage(static, curve, scale)
    d_dynamic = miner_damage(dynamic, curve, scale)
    return d_dynamic / d_static if d_static > 0 else float("nan")
