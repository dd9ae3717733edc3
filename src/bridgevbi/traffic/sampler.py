"""Monte Carlo traffic streams (TVDUM, Li et al. 2018, Fig. 2 and Table 2).

:func:`sample_traffic` turns a configuration (``schemas/traffic.schema.json``, every key
with its description and default) into a traffic table (:mod:`bridgevbi.traffic.table`).
Per lane, in its direction of travel, each vehicle gets

* a **class** (database id) from a mix: uniform over M1–M7 by default (TVDUM Table 2), the
  TVDUM survey's 3:7 passenger-vehicle-to-truck ratio (``tvdum_survey``: M1, the two-axle
  model that stands for categories 1–2, 30 %; M2–M7 70 % in equal shares), or given shares;
* a **gross weight** W [kN], by ``weight.model``:

  - ``empty_loaded`` (the default): each class between its own empty (tare) weight W_e and
    legal (fully loaded) weight W_l (database ``tare_weight``, ``legal_weight``, or
    ``per_class``), W = W_e + (W_l − W_e) X with X a two-component beta mixture,
    f_X = p B(x; a_e, b_e) + (1 − p) B(x; a_l, b_l): an empty-or-part-loaded hump near the tare
    and a loaded hump near the legal weight (defaults p = 0.3, (a_e, b_e) = (2, 8),
    (a_l, b_l) = (8, 2)).  WIM gross-weight histograms are multi-peaked in this way: Fan,
    Wu, Zhou, Wu & Liu, "Stochastic vehicle load simulation for small- and medium-span
    bridges based on weigh-in-motion monitoring" (PubMed Central PMC12986828) fit a
    multi-peak Gaussian mixture to Chinese WIM data; O'Brien, Enright & Getachew (2010,
    J. Bridge Eng., as recalled) fit mixtures to WIM weight histograms.  Beta components
    instead of Gaussians keep W inside [W_e, W_l], which the builders can represent.  The
    share and shapes are assumptions, to be fitted to WIM data where available
    (:func:`fit_empty_loaded` gives ``per_class`` entries);
  - ``tvdum_table2``: TVDUM Table 2's single lognormal for every class (reading below), or
    a lognormal given by mean/sd or mu/sigma, global or per class;
  - ``database``: each class's database weight, no randomness.

  Either random model is conditioned on [``min_factor`` × the lightest weight the class's
  model can represent, upper bound]: the database vehicles cannot be scaled arbitrarily
  light, because their unsprung masses stay fixed (:func:`lightest_weight_kN`; 1.2 × that
  by default, 28–85 kN for M1–M7, below every tare weight of the database);
* **axle loads** W × the class's axle-load fractions (the database entry's loads divided
  by their sum) and the class's **axle spacings**; the table's ``loaded_fraction`` column is
  W / W_l [-] (NaN for a class without a legal weight);
* a **clear gap** to the vehicle ahead [m], from the rear axle of the leader to the front
  axle of the follower (the models are axle sets: a positive gap means no overlap), from a
  gamma (TVDUM busy operation), lognormal (general operation) or fixed distribution;
* a **speed** [m/s], fixed (default 60 km/h, TVDUM Table 4) or from a normal, uniform or
  lognormal distribution (truncated to [min, max]), constant while it crosses.

**TVDUM Table 2 units** (the paper gives none; arithmetic in ``TVDUM_TABLE2.md``):

* weight lognormal "μ = 1.667, σ = 0.816": the mean and standard deviation of W in units of
  100 kN, i.e. mean 166.7 kN, sd 81.6 kN (log-space σ = 0.4635, median 149.7 kN). Read as
  log-space parameters of W in 10 kN or in tonnes the median would be 52–53 kN and 78 % of
  the vehicles would lie below the 100 kN bottom of the Fig. 8 weight axis;
* general operation, lognormal "μ = 4.827, σ = 0.111": log-space parameters of the clear gap
  in decimetres, ln(gap / 1 dm) ~ N(4.827, 0.111²): mean gap 12.56 m;
* busy operation, gamma "α = 12.907, λ = 7.235": shape α and rate λ [1/m] of the clear gap:
  mean 1.784 m, sd 0.497 m.

With the uniform M1–M7 mix (mean axle-set length 10.11 m) 100 vehicles then span about
2250 m (general) and 1180 m (busy) from the first to the last front axle, which fills the
0–3000 m and 0–1500 m axes of TVDUM Fig. 8 (a), (b); the mean front-to-front spacings,
22.7 m and 11.9 m, lie inside the 5–30 m range of TVDUM Table 4.

**Entry times.** In a lane, the follower's entry time follows from the leader's, the gap g
and the speeds: with equal speeds t_f = t_l + (g + L_l)/v, L_l the leader's axle-set length.
When speeds differ within a lane, g is the *smallest* clear gap of the pair while the
follower's front axle is inside ``no_overlap_zone`` (metres from the deck entry along the
direction of travel); the gap varies linearly with position, so that minimum lies at one end
of the zone, and no two vehicles of a lane overlap anywhere in the zone (outside it a faster
vehicle may run into a slower one; those positions are not simulated).  The first vehicle
of a lane enters at U·h̄/v₁, U uniform on [0, 1) and h̄ the mean gap plus the mean
axle-set length, so that lanes are not aligned at t = 0.

**Randomness.** Only ``numpy.random.Generator`` streams from ``SeedSequence(seed,
spawn_key=(lane, c))`` — identical to ``SeedSequence(seed).spawn(lane + 1)[lane].spawn(c +
1)[c]`` — with c = 0 class, 1 weight, 2 gap, 3 speed, 4 phase.  Every variate is an
inverse-CDF transform of one uniform, so a lane's stream does not depend on which other
lanes are sampled, on the order of sampling, or on whether it is cut by a number of
vehicles or a duration (the first n vehicles are the same).
"""

from __future__ import annotations

import copy
import math
from typing import Any, cast

import numpy as np
import scipy.stats

from bridgevbi.config.loading import read_mapping
from bridgevbi.config.schema import load_schema, schema_default, validate_against_schema
from bridgevbi.errors import ScenarioError
from bridgevbi.traffic.table import make_table
from bridgevbi.validate import check_keys
from bridgevbi.vehicles.database import load_vehicle_database
from bridgevbi.vehicles.model import GRAVITY

#: The TVDUM vehicle classes (Table 1) in the database.
TVDUM_CLASSES = ("M1", "M2", "M3", "M4", "M5", "M6", "M7")

#: TVDUM Table 2 gross weight: mean and standard deviation [kN] (see the module docstring).
TVDUM_WEIGHT = {"mean": 166.7, "sd": 81.6}

#: TVDUM Table 2 clear-gap distributions [m] (see the module docstring).
TVDUM_SPACING = {
    "general": {"distribution": "lognormal", "mu": 4.827 + math.log(0.1), "sigma": 0.111},
    "busy": {"distribution": "gamma", "shape": 12.907, "rate": 7.235},
}

#: Default per-class weight model: share of empty vehicles and the beta shapes (a, b) of the
#: empty and loaded humps of X = (W - W_e) / (W_l - W_e) (assumptions; module docstring).
EMPTY_LOADED: dict[str, Any] = {"empty_share": 0.3, "empty_beta": (2.0, 8.0), "loaded_beta": (8.0, 2.0)}

#: Weight models (``weight.model``).
WEIGHT_MODELS = ("empty_loaded", "tvdum_table2", "database")

#: Default speed: 60 km/h (TVDUM Table 4 runs) [m/s].
DEFAULT_SPEED = {"distribution": "fixed", "value": 60.0 / 3.6}

DEFAULT_N_VEHICLES = 100
DEFAULT_ZONE = (-100.0, 400.0)
_N_COMPONENTS = 5  # class, weight, gap, speed, phase


# --------------------------------------------------------------------------- distributions


class _Fixed:
    def __init__(self, value):
        self.value = float(value)
        self.lower = self.upper = self.value

    def ppf(self, u):
        return np.full(np.shape(u), self.value)

    def cdf(self, x):
        return (np.asarray(x, float) >= self.value).astype(float)

    def mean(self):
        return self.value


class _Truncated:
    """A scipy distribution conditioned on [lower, upper], sampled by inverse CDF."""

    def __init__(self, frozen, lower=None, upper=None):
        self.frozen = frozen
        self.lower = -np.inf if lower is None else float(lower)
        self.upper = np.inf if upper is None else float(upper)
        self.f_lo = float(frozen.cdf(self.lower)) if lower is not None else 0.0
        self.f_hi = float(frozen.cdf(self.upper)) if upper is not None else 1.0
        if not self.f_hi > self.f_lo:
            raise ValueError("the truncation interval has no probability")

    def ppf(self, u):
        q = self.f_lo + np.asarray(u, float) * (self.f_hi - self.f_lo)
        return np.clip(self.frozen.ppf(q), self.lower, self.upper)

    def cdf(self, x):
        x = np.clip(np.asarray(x, float), self.lower, self.upper)
        return (self.frozen.cdf(x) - self.f_lo) / (self.f_hi - self.f_lo)

    def mean(self):
        if self.f_lo == 0.0 and self.f_hi == 1.0:
            return float(self.frozen.mean())
        return float(self.frozen.expect(lb=self.lower, ub=self.upper, conditional=True))


class _BetaMixture:
    """W = lo + (hi - lo) X, X ~ p Beta(a_e, b_e) + (1 - p) Beta(a_l, b_l), conditioned on
    [lower, upper] ⊂ [lo, hi]; sampled by inverse CDF (vectorised bisection), so one uniform
    gives one weight, monotonically."""

    def __init__(self, lo, hi, p, empty, loaded, lower=None, upper=None):
        self.lo, self.hi, self.p = float(lo), float(hi), float(p)
        self.parts = (scipy.stats.beta(*empty), scipy.stats.beta(*loaded))
        self.lower = self.lo if lower is None else max(self.lo, float(lower))
        self.upper = self.hi if upper is None else min(self.hi, float(upper))
        if not self.upper > self.lower:
            raise ValueError("the truncation interval has no probability")
        self.f_lo = self._raw_cdf(self.lower)
        self.f_hi = self._raw_cdf(self.upper)
        if not self.f_hi > self.f_lo:
            raise ValueError("the truncation interval has no probability")

    def _raw_cdf(self, w):
        x = (np.asarray(w, float) - self.lo) / (self.hi - self.lo)
        return self.p * self.parts[0].cdf(x) + (1.0 - self.p) * self.parts[1].cdf(x)

    def cdf(self, w):
        w = np.clip(np.asarray(w, float), self.lower, self.upper)
        return (self._raw_cdf(w) - self.f_lo) / (self.f_hi - self.f_lo)

    def ppf(self, u):
        q = self.f_lo + np.asarray(u, float) * (self.f_hi - self.f_lo)
        a = np.full(np.shape(q), self.lower)
        b = np.full(np.shape(q), self.upper)
        for _ in range(60):  # 2^-60 of the interval: below double precision of W
            mid = 0.5 * (a + b)
            below = self._raw_cdf(mid) < q
            a = np.where(below, mid, a)
            b = np.where(below, b, mid)
        return 0.5 * (a + b)


def _lognormal_params(cfg: dict, key: str, what: str, default=None) -> tuple[float, float]:
    """(mu, sigma) of ln(x) from {mean, sd} or {mu, sigma}."""
    has_ms = "mean" in cfg or "sd" in cfg
    has_log = "mu" in cfg or "sigma" in cfg
    if has_ms and has_log:
        raise ScenarioError(key, f"give either mean and sd or mu and sigma of the {what}, not both")
    if not has_ms and not has_log:
        if default is None:
            raise ScenarioError(key, f"give mean and sd [{what}] or mu and sigma of its logarithm")
        cfg = default
        has_ms = "mean" in cfg
    if has_ms:
        for k in ("mean", "sd"):
            if k not in cfg:
                raise ScenarioError(f"{key}.{k}", f"missing (the lognormal needs mean and sd of the {what})")
        cv2 = (float(cfg["sd"]) / float(cfg["mean"])) ** 2
        sigma = math.sqrt(math.log1p(cv2))
        return math.log(float(cfg["mean"])) - 0.5 * sigma**2, sigma
    for k in ("mu", "sigma"):
        if k not in cfg:
            raise ScenarioError(f"{key}.{k}", "missing (the lognormal needs mu and sigma of ln x)")
    return float(cfg["mu"]), float(cfg["sigma"])


def _lognormal(mu, sigma):
    return scipy.stats.lognorm(s=sigma, scale=math.exp(mu))


def _only(cfg: dict, allowed: set, key: str, what: str):
    check_keys(
        [k for k in cfg if k != "distribution"], allowed, key, problem=f"not used by the {what} distribution"
    )


def gap_distribution(cfg: dict, key: str = "spacing"):
    """The clear-gap distribution [m] of a ``spacing`` entry (object with ``ppf``, ``cdf``)."""
    kind = cfg["distribution"]
    if kind == "fixed":
        _only(cfg, {"value"}, key, kind)
        if "value" not in cfg:
            raise ScenarioError(f"{key}.value", "missing (the fixed gap [m])")
        return _Fixed(cfg["value"])
    if kind == "gamma":
        _only(cfg, {"shape", "rate", "scale", "mean"}, key, kind)
        if "shape" not in cfg:
            raise ScenarioError(f"{key}.shape", "missing (the gamma shape alpha)")
        given = [k for k in ("rate", "scale", "mean") if k in cfg]
        if len(given) != 1:
            raise ScenarioError(key, "give exactly one of rate [1/m], scale [m] or mean [m] of the gamma gap")
        a = float(cfg["shape"])
        scale = {"rate": lambda v: 1.0 / v, "scale": lambda v: v, "mean": lambda v: v / a}[given[0]](
            float(cfg[given[0]])
        )
        return _Truncated(scipy.stats.gamma(a=a, scale=scale))
    _only(cfg, {"mean", "sd", "mu", "sigma"}, key, kind)
    mu, sigma = _lognormal_params(cfg, key, "gap [m]")
    return _Truncated(_lognormal(mu, sigma))


def speed_distribution(cfg: dict, key: str = "speed"):
    """The speed distribution [m/s] of a ``speed`` entry."""
    kind = cfg.get("distribution", "fixed")
    if kind == "fixed":
        _only(cfg, {"value"}, key, kind)
        return _Fixed(cfg.get("value", DEFAULT_SPEED["value"]))
    if kind == "uniform":
        _only(cfg, {"min", "max"}, key, kind)
        for k in ("min", "max"):
            if k not in cfg:
                raise ScenarioError(f"{key}.{k}", "missing (the uniform speed bounds [m/s])")
        lo, hi = float(cfg["min"]), float(cfg["max"])
        if not hi > lo:
            raise ScenarioError(f"{key}.max", f"expected max > min = {lo} [m/s]")
        return _Truncated(scipy.stats.uniform(loc=lo, scale=hi - lo), lo, hi)
    lo, hi = float(cfg.get("min", 1.0)), float(cfg.get("max", 50.0))
    if not hi > lo:
        raise ScenarioError(f"{key}.max", f"expected max > min = {lo} [m/s]")
    if kind == "normal":
        _only(cfg, {"mean", "sd", "min", "max"}, key, kind)
        for k in ("mean", "sd"):
            if k not in cfg:
                raise ScenarioError(f"{key}.{k}", "missing (the normal speed's mean and sd [m/s])")
        frozen = scipy.stats.norm(loc=float(cfg["mean"]), scale=float(cfg["sd"]))
    else:
        _only(cfg, {"mean", "sd", "mu", "sigma", "min", "max"}, key, kind)
        frozen = _lognormal(*_lognormal_params(cfg, key, "speed [m/s]"))
    try:
        return _Truncated(frozen, lo, hi)
    except ValueError:
        raise ScenarioError(
            key, f"the distribution has no probability in [min, max] = [{lo}, {hi}] m/s"
        ) from None


def lightest_weight_kN(entry: dict) -> float:
    """The lightest gross weight [kN] a database model can be scaled to (exclusive bound).

    Scaling to W multiplies the axle loads (and a tractor's body mass) by W/W₀ and keeps the
    axle masses m_i, so with f_i = W₀,i/W₀ the model needs f_i W > g m_i for every axle and,
    for a tractor semi-trailer, a positive kingpin load
    Σ_tractor (f_i W − g m_i) − g m_t W/W₀ > 0.
    """
    p = entry["parameters"]
    loads = np.asarray(p["axle_loads"], float)
    w0 = loads.sum()
    f = loads / w0
    m = np.asarray(p["axle_masses"], float)
    w = float(np.max(GRAVITY * m / f))
    if entry["model"] == "tractor_semitrailer":
        nt = int(p["tractor_axles"])
        denom = f[:nt].sum() - GRAVITY * float(p["tractor_body_mass"]) / w0
        w = max(w, GRAVITY * m[:nt].sum() / denom if denom > 0 else np.inf)
    return w / 1e3


# --------------------------------------------------------------------------- configuration


def _class_mix(spec, key: str, db: dict) -> tuple[list, np.ndarray]:
    if spec == "uniform":
        shares = {m: 1.0 for m in TVDUM_CLASSES}
    elif spec == "tvdum_survey":
        shares = {"M1": 0.3, **{m: 0.7 / 6 for m in TVDUM_CLASSES[1:]}}
    else:
        shares = {m: float(v) for m, v in spec.items()}
    check_keys(shares, sorted(db), key, problem="unknown database id")
    for m in shares:
        if "axle_loads" not in db[m]["parameters"]:
            raise ScenarioError(f"{key}.{m}", "this database vehicle has no axle loads to scale")
    total = sum(shares.values())
    if not total > 0:
        raise ScenarioError(key, "expected at least one positive share")
    models = [m for m, v in shares.items() if v > 0]
    return models, np.array([shares[m] / total for m in models])


_LOGNORMAL_KEYS = {"mean", "sd", "mu", "sigma", "min", "max"}
_MIXTURE_KEYS = {"empty_share", "empty_beta", "loaded_beta"}


def class_weights_kN(entry: dict, override: dict | None = None, key: str = "weight") -> tuple[float, float]:
    """(empty, legal) gross weight [kN] of a database class, ``override`` {tare, legal} [kN]
    replacing the database's ``tare_weight``/``legal_weight`` [N]."""
    override = override or {}
    out = []
    for name, db_name in (("tare", "tare_weight"), ("legal", "legal_weight")):
        if name in override:
            out.append(float(override[name]))
        elif db_name in entry:
            out.append(float(entry[db_name]) / 1e3)
        else:
            raise ScenarioError(
                f"{key}.{name}",
                f"the database entry has no {db_name}; give {name} [kN] "
                "in weight.per_class or use weight.model: tvdum_table2",
            )
    if not out[1] > out[0] > 0:
        raise ScenarioError(
            f"{key}.legal", f"expected 0 < tare < legal [kN], got tare {out[0]:g}, legal {out[1]:g}"
        )
    return out[0], out[1]


def legal_weight_kN(entry: dict, override: dict | None = None) -> float:
    """The legal (fully loaded) gross weight [kN] of a class, NaN if the database has none."""
    if override and "legal" in override:
        return float(override["legal"])
    return float(entry["legal_weight"]) / 1e3 if "legal_weight" in entry else float("nan")


def _beta_pair(value, key):
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ScenarioError(key, f"expected [a, b], two beta shape parameters > 0, got {value!r}") from None
    if not (a > 0 and b > 0 and math.isfinite(a) and math.isfinite(b)):
        raise ScenarioError(key, f"expected [a, b], two beta shape parameters > 0, got {value!r}")
    return a, b


def _mixture_params(cfg: dict, key: str, base: dict) -> dict:
    out = dict(base)
    if "empty_share" in cfg:
        p = float(cfg["empty_share"])
        if not 0.0 <= p <= 1.0:
            raise ScenarioError(
                f"{key}.empty_share", f"expected a share in [0, 1], got {cfg['empty_share']!r}"
            )
        out["empty_share"] = p
    for name in ("empty_beta", "loaded_beta"):
        if name in cfg:
            out[name] = _beta_pair(cfg[name], f"{key}.{name}")
    return out


def _weight_distributions(cfg: dict, key: str, models: list, db: dict) -> dict:
    """``{class: distribution of W [kN]}`` (object with ``ppf``, ``cdf``) of a ``weight`` entry."""
    model = cfg.get("model", "empty_loaded")
    if model not in WEIGHT_MODELS:
        raise ScenarioError(f"{key}.model", f"expected one of {list(WEIGHT_MODELS)}, got {model!r}")
    per = cfg.get("per_class", {})
    check_keys(per, sorted(db), f"{key}.per_class", problem="unknown database id")
    if model == "database":
        check_keys(cfg, ("model",), key, problem="not used with model: database")
        return {m: _Fixed(sum(db[m]["parameters"]["axle_loads"]) / 1e3) for m in models}
    allowed = {"model", "per_class", "min_factor"} | (
        _MIXTURE_KEYS if model == "empty_loaded" else _LOGNORMAL_KEYS
    )
    extra = sorted(set(cfg) - allowed)
    if extra:
        other = "tvdum_table2" if model == "empty_loaded" else "empty_loaded"
        hint = f" (a key of model {other})" if extra[0] in _LOGNORMAL_KEYS | _MIXTURE_KEYS else ""
        raise ScenarioError(
            f"{key}.{extra[0]}", f"not used by weight model {model}{hint}; expected {sorted(allowed)}"
        )
    per_allowed = (
        {"tare", "legal"} | _MIXTURE_KEYS if model == "empty_loaded" else {"mean", "sd", "mu", "sigma"}
    )
    for m, spec in per.items():
        check_keys(spec, per_allowed, f"{key}.per_class.{m}", problem=f"not used by weight model {model}")
    factor = float(cfg.get("min_factor", 1.2))
    out: dict[str, _BetaMixture | _Truncated] = {}
    if model == "empty_loaded":
        base = _mixture_params(cfg, key, EMPTY_LOADED)
        for m in models:
            kk = f"{key}.per_class.{m}"
            spec = per.get(m, {})
            tare, legal = class_weights_kN(db[m], spec, kk)
            par = _mixture_params(spec, kk, base)
            lo = max(tare, factor * lightest_weight_kN(db[m]))
            try:
                out[m] = _BetaMixture(
                    tare, legal, par["empty_share"], par["empty_beta"], par["loaded_beta"], lower=lo
                )
            except ValueError:
                raise ScenarioError(
                    kk,
                    f"class {m}: the legal weight {legal:.2f} kN is below the lightest "
                    f"weight {lo:.2f} kN its model can represent",
                ) from None
        return out
    glob = {k: cfg[k] for k in ("mean", "sd", "mu", "sigma") if k in cfg}
    mu_sigma = _lognormal_params(glob, key, "weight [kN]", default=TVDUM_WEIGHT)
    w_max = float(cfg.get("max", 1000.0))
    for m in models:
        mu, sigma = _lognormal_params(per[m], f"{key}.per_class.{m}", "weight [kN]") if m in per else mu_sigma
        lo = factor * lightest_weight_kN(db[m])
        if "min" in cfg:
            lo = max(lo, float(cfg["min"]))
        if not w_max > lo:
            raise ScenarioError(f"{key}.max", f"expected more than the lower bound {lo:.2f} kN of class {m}")
        try:
            out[m] = _Truncated(_lognormal(mu, sigma), lo, w_max)
        except ValueError:
            raise ScenarioError(
                key, f"class {m}: no probability between {lo:.2f} and {w_max:.2f} kN"
            ) from None
    return out


def fit_empty_loaded(table, min_vehicles: int = 30, database=None) -> dict:
    """Fit the ``empty_loaded`` weight model to measured traffic (e.g. a WIM table).

    For each class (``model`` column) with at least ``min_vehicles`` vehicles, the empty
    weight W_e is the smaller of the database tare and the lightest measured weight, the legal
    weight W_l the larger of the database legal weight and the heaviest measured weight
    (so every record lies in [W_e, W_l]); p and the two beta shapes maximise the likelihood
    of X = (W − W_e)/(W_l − W_e) under p B(a_e, b_e) + (1 − p) B(a_l, b_l), with the empty
    hump's mean kept below the loaded one's (the labels do not swap).

    Returns
    -------
    dict
        ``{class: {tare, legal [kN], empty_share, empty_beta, loaded_beta}}``, the
        ``weight.per_class`` entries of the sampler configuration.
    """
    import scipy.optimize

    db = load_vehicle_database(database)
    out = {}
    for m, rows in table.groupby("model", sort=True):
        w = rows["gross_weight_kN"].to_numpy(float)
        if w.size < int(min_vehicles) or m not in db:
            continue
        e = db[m]
        tare = min(float(e.get("tare_weight", np.inf)) / 1e3, float(w.min()))
        legal = max(float(e.get("legal_weight", -np.inf)) / 1e3, float(w.max()))
        span = legal - tare
        # pad the range by half a percent so that no record sits on a density zero of the betas
        tare, legal = tare - 0.005 * span, legal + 0.005 * span
        x = (w - tare) / (legal - tare)

        def nll(theta, x=x):  # x bound now: the optimiser calls nll within this iteration only
            p = 1.0 / (1.0 + math.exp(-theta[0]))
            ae, be, al, bl = np.exp(theta[1:])
            if ae / (ae + be) >= al / (al + bl):
                return 1e10
            f = p * scipy.stats.beta.pdf(x, ae, be) + (1 - p) * scipy.stats.beta.pdf(x, al, bl)
            return -float(np.sum(np.log(np.maximum(f, 1e-300))))

        a0 = EMPTY_LOADED
        theta0 = np.array(
            [
                math.log(a0["empty_share"] / (1 - a0["empty_share"])),
                *np.log(a0["empty_beta"]),
                *np.log(a0["loaded_beta"]),
            ]
        )
        res = scipy.optimize.minimize(
            nll, theta0, method="Nelder-Mead", options={"maxiter": 4000, "xatol": 1e-6, "fatol": 1e-8}
        )
        p = 1.0 / (1.0 + math.exp(-res.x[0]))
        ae, be, al, bl = (float(v) for v in np.exp(res.x[1:]))
        out[str(m)] = {
            "tare": float(tare),
            "legal": float(legal),
            "empty_share": float(p),
            "empty_beta": [ae, be],
            "loaded_beta": [al, bl],
        }
    return out


def _unknown_keys(data, schema: dict, root: dict, key: str) -> None:
    """Name an unknown key by its own path (the schema check names only its parent)."""
    while "$ref" in schema:
        schema = root["$defs"][schema["$ref"].rsplit("/", 1)[-1]]
    if isinstance(data, dict) and schema.get("type") == "object":
        props = schema.get("properties", {})
        if schema.get("additionalProperties") is False:
            check_keys(data, sorted(props), key)
        for k, v in data.items():
            if k in props:
                _unknown_keys(v, props[k], root, f"{key}.{k}" if key else str(k))
    elif isinstance(data, list) and isinstance(schema.get("items"), dict):
        for i, v in enumerate(data):
            _unknown_keys(v, schema["items"], root, f"{key}[{i}]")


def resolve_config(config) -> dict:
    """The validated configuration with every default filled in, one entry per lane.

    Parameters
    ----------
    config : dict, str or Path
        The configuration, or the path of its YAML file.
    """
    config, _ = read_mapping(config, "traffic")
    schema = load_schema("traffic")
    _unknown_keys(config, schema, schema, "")
    validate_against_schema(config, schema)
    zone = [float(v) for v in config.get("no_overlap_zone", DEFAULT_ZONE)]
    if not zone[0] <= 0.0 <= zone[1]:
        raise ScenarioError("no_overlap_zone", f"expected [start <= 0, end >= 0] [m], got {zone}")
    top = {
        k: config[k]
        for k in ("operation", "n_vehicles", "duration", "classes", "weight", "spacing", "speed")
        if k in config
    }
    lanes = []
    seen = set()
    for i, lane in enumerate(config.get("lanes", schema_default("traffic", "lanes"))):
        if lane["lane"] in seen:
            raise ScenarioError(
                f"lanes[{i}].lane", f"lane {lane['lane']} is given twice; expected unique lanes"
            )
        seen.add(lane["lane"])
        merged = {**top, **lane}
        if "n_vehicles" in merged and "duration" in merged:
            k = (
                f"lanes[{i}].duration"
                if "duration" in lane
                else (f"lanes[{i}].n_vehicles" if "n_vehicles" in lane else "duration")
            )
            raise ScenarioError(k, "give n_vehicles or duration, not both")
        if "n_vehicles" not in merged and "duration" not in merged:
            merged["n_vehicles"] = DEFAULT_N_VEHICLES
        op = merged.get("operation", "general")
        merged["operation"] = op
        merged.setdefault("spacing", copy.deepcopy(TVDUM_SPACING[op]))
        merged.setdefault("speed", copy.deepcopy(DEFAULT_SPEED))
        merged.setdefault("classes", "uniform")
        merged.setdefault("weight", {})
        merged.setdefault("direction", schema_default("traffic", "lanes.direction"))
        merged["_keys"] = {k: (f"lanes[{i}].{k}" if k in lane else k) for k in merged}
        lanes.append(merged)
    return {
        "method": "monte_carlo",
        "seed": int(config.get("seed", schema_default("traffic", "seed"))),
        "vehicle_database": config.get("vehicle_database"),
        "bridge_length": float(config.get("bridge_length", schema_default("traffic", "bridge_length"))),
        "no_overlap_zone": zone,
        "lanes": lanes,
    }


# --------------------------------------------------------------------------- sampling

#: Most vehicles sampled in one lane, and the memory a vehicle takes in the traffic table
#: while it is sampled (peak of the sampler, measured with tracemalloc: about 900 bytes; the
#: finished table holds 280) [bytes].
MAX_VEHICLES_PER_LANE = 2_000_000
_BYTES_PER_VEHICLE = 900


def _lane_rngs(seed: int, lane: int) -> list:
    return [
        np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(lane, c))) for c in range(_N_COMPONENTS)
    ]


def _sample_lane(spec: dict, seed: int, db: dict, zone, bridge_length: float) -> dict:
    keys = spec["_keys"]
    models, shares = _class_mix(spec["classes"], keys["classes"], db)
    weights = _weight_distributions(spec["weight"], keys["weight"], models, db)
    gap = gap_distribution(spec["spacing"], keys["spacing"])
    speed = speed_distribution(spec["speed"], keys["speed"])
    params = [db[m]["parameters"] for m in models]
    lengths = np.array([math.fsum(p["axle_spacings"]) for p in params])
    fractions = [np.asarray(p["axle_loads"], float) / math.fsum(p["axle_loads"]) for p in params]
    cum = np.cumsum(shares)
    h_mean = gap.mean() + float(shares @ lengths)

    r_class, r_weight, r_gap, r_speed, r_phase = _lane_rngs(seed, spec["lane"])
    n_target = spec.get("n_vehicles")
    # a lane has n_vehicles or a duration [s] (resolve_config): duration is read only without n_vehicles
    duration = cast(float, spec.get("duration"))
    u_phase = r_phase.random()
    uc: list[np.ndarray] = []
    uw: list[np.ndarray] = []
    ug: list[np.ndarray] = []
    uv: list[np.ndarray] = []
    expected = n_target if n_target is not None else duration * speed.mean() / h_mean
    if expected > MAX_VEHICLES_PER_LANE:
        which = keys["n_vehicles"] if n_target is not None else keys["duration"]
        raise ScenarioError(
            which,
            f"lane {spec['lane']} would hold about {expected:.3g} vehicles "
            f"(mean headway {h_mean:.3g} m at {speed.mean():.3g} m/s), more than "
            f"the {MAX_VEHICLES_PER_LANE:.0e} a table can hold in memory here "
            f"(about {MAX_VEHICLES_PER_LANE * _BYTES_PER_VEHICLE / 1e9:.0f} GB); "
            "sample a long record in parts",
        )
    chunk = n_target or max(64, int(1.2 * duration * speed.mean() / h_mean) + 16)
    while True:
        for arr, rng in ((uc, r_class), (uw, r_weight), (ug, r_gap), (uv, r_speed)):
            arr.append(rng.random(chunk))
        cls = np.minimum(np.searchsorted(cum, np.concatenate(uc), side="right"), len(models) - 1)
        v = speed.ppf(np.concatenate(uv))
        g = gap.ppf(np.concatenate(ug))
        L = lengths[cls]
        ratio = v[:-1] / v[1:]  # leader / follower
        s_star = np.where(ratio > 1.0, zone[0], zone[1])
        dt = (g[1:] + L[:-1] - s_star * (ratio - 1.0)) / v[:-1]
        t = u_phase * h_mean / v[0] + np.concatenate([[0.0], np.cumsum(dt)])
        if n_target is not None:
            n = n_target
            break
        if t[-1] >= duration:
            n = int(np.searchsorted(t, duration, side="left"))
            break
        chunk = max(64, len(t) // 2)
    cls, v, t = cls[:n], v[:n], t[:n]
    u_w = np.concatenate(uw)[:n]
    w = np.empty(n)
    for j, m in enumerate(models):
        sel = cls == j
        w[sel] = weights[m].ppf(u_w[sel])
    per = (
        spec["weight"].get("per_class", {})
        if spec["weight"].get("model", "empty_loaded") == "empty_loaded"
        else {}
    )
    legal = np.array([legal_weight_kN(db[m], per.get(m)) for m in models])
    d = int(spec["direction"])
    return {
        "loaded_fraction": w / legal[cls],
        "lane": np.full(n, spec["lane"]),
        "direction": np.full(n, d),
        "model": [models[c] for c in cls],
        "gross_weight_kN": w,
        "axle_loads_kN": [list(fractions[c] * wi) for c, wi in zip(cls, w)],
        "axle_spacings_m": [list(params[c]["axle_spacings"]) for c in cls],
        "speed_mps": v,
        "entry_time_s": t,
        "position_m": -v * t if d > 0 else bridge_length + v * t,
    }


def sample_traffic(config, seed: int | None = None, database=None):
    """A Monte Carlo traffic stream: one traffic table for all configured lanes.

    Parameters
    ----------
    config : dict, str or Path
        Configuration (``schemas/traffic.schema.json``) or the path of its YAML file.
    seed : int, optional
        Replaces ``config["seed"]`` (default 0).
    database : path, optional
        Vehicle database; default ``config["vehicle_database"]`` or the package's.

    Returns
    -------
    pandas.DataFrame
        The traffic table (:mod:`bridgevbi.traffic.table`), sorted by entry time and lane,
        ``vehicle_id`` 0, 1, … in that order, with the extra column ``loaded_fraction``
        (gross weight / the class's legal weight [-]).  ``attrs``: ``source``, ``seed``,
        ``bridge_length_m``, ``lanes`` (lane, direction, n_vehicles or duration_s) and the
        resolved ``config``.
    """
    cfg = resolve_config(config)
    if seed is not None:
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ScenarioError("seed", f"expected an integer >= 0, got {seed!r}")
        cfg["seed"] = int(seed)
    db = load_vehicle_database(database or cfg["vehicle_database"])
    parts = [
        _sample_lane(spec, cfg["seed"], db, cfg["no_overlap_zone"], cfg["bridge_length"])
        for spec in cfg["lanes"]
    ]
    cols: dict[str, np.ndarray | list] = {}
    for name in (
        "lane",
        "direction",
        "gross_weight_kN",
        "speed_mps",
        "entry_time_s",
        "position_m",
        "loaded_fraction",
    ):
        cols[name] = np.concatenate([p[name] for p in parts])
    for name in ("model", "axle_loads_kN", "axle_spacings_m"):
        cols[name] = [x for p in parts for x in p[name]]
    order = np.lexsort((cols["lane"], cols["entry_time_s"]))
    cols = {k: ([v[i] for i in order] if isinstance(v, list) else v[order]) for k, v in cols.items()}
    cols["vehicle_id"] = np.arange(order.size)
    lanes_meta = [
        {
            "lane": s["lane"],
            "direction": s["direction"],
            **({"n_vehicles": s["n_vehicles"]} if "n_vehicles" in s else {"duration_s": s["duration"]}),
        }
        for s in cfg["lanes"]
    ]
    public = {**cfg, "lanes": [{k: v for k, v in s.items() if k != "_keys"} for s in cfg["lanes"]]}
    attrs = {
        "source": "monte_carlo",
        "seed": cfg["seed"],
        "bridge_length_m": cfg["bridge_length"],
        "lanes": lanes_meta,
        "config": public,
    }
    durations = {s.get("duration") for s in cfg["lanes"]}
    if len(durations) == 1 and None not in durations:
        attrs["stream_duration_s"] = float(durations.pop())
    return make_table(cols, attrs=attrs, extra={"loaded_fraction": ("float64", cols.pop("loaded_fraction"))})
