"""Tests of bridgevbi.road against independent references.

Every assertion states its tolerance and why.  Random realisations use fixed seeds, so the
statistical checks are deterministic; their tolerances are nevertheless set several
standard errors wide so that they would also hold for other seeds.
"""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest
from scipy import signal

from bridgevbi.errors import ScenarioError
from bridgevbi.road.features import feature_elevation
from bridgevbi.road.iso8608 import (
    ISO8608_CLASSES,
    REFERENCE_SPATIAL_FREQUENCY,
    generate_roughness,
    iso8608_psd,
    roughness_components,
)
from bridgevbi.road.profile import RoadProfile, build_road_profile

# Float64 arithmetic on O(1) quantities: anything beyond a few ulps is a formula error.
EXACT = 1e-12


def rng(seed=0):
    return np.random.default_rng(seed)


def band_variance_w2(gd_n0, n_low, n_high):
    """Analytic integral of Gd(n) = Gd(n0) (n/n0)^-2 over [n_low, n_high] [m^2]."""
    n0 = 0.1
    return gd_n0 * n0**2 * (1.0 / n_low - 1.0 / n_high)


# --------------------------------------------------------------------------- ISO 8608


def test_class_values_match_iso8608_table():
    # Geometric means of ISO 8608 Table 1 (Gd(n0) in 1e-6 m^3), typed from the standard;
    # decimal -> float conversion only, hence EXACT.
    table = {"A": 16, "B": 64, "C": 256, "D": 1024, "E": 4096, "F": 16384, "G": 65536, "H": 262144}
    assert set(ISO8608_CLASSES) == set(table)
    for letter, value in table.items():
        assert ISO8608_CLASSES[letter] == pytest.approx(value * 1e-6, rel=EXACT)
    assert REFERENCE_SPATIAL_FREQUENCY == 0.1


def test_psd_formula_at_hand_computed_points():
    # Hand values of Gd(n0) (n/n0)^-w; EXACT because only powers are involved.
    gd = 64e-6
    n = np.array([0.1, 0.2, 1.0, 0.05])
    expected = gd * np.array([1.0, 0.25, 0.01, 4.0])
    np.testing.assert_allclose(iso8608_psd(n, gd), expected, rtol=EXACT)
    assert iso8608_psd(0.2, gd, waviness=3.0) == pytest.approx(gd / 8.0, rel=EXACT)
    assert iso8608_psd(0.1, gd, waviness=1.7) == pytest.approx(gd, rel=EXACT)


def test_fft_equals_direct_shinozuka_sum():
    # The FFT synthesis must reproduce sum a_i cos(2 pi n_i x + theta_i) evaluated
    # directly at the grid points.  A nonzero x_start checks the phase reference.  The sum
    # has ~4000 terms of size <= max|r|, so rounding of the direct sum is ~1e-13 of max|r|;
    # 1e-10 relative leaves a margin but catches any scaling or phase error.
    kwargs = dict(road_class="C", band=(0.1, 5.0), dx=0.1)
    x, r = generate_roughness(-20.0, 30.0, rng(11), **kwargs)
    comps = roughness_components(-20.0, 30.0, rng(11), **kwargs)
    assert x.size == 501 and x[0] == -20.0 and x[-1] == pytest.approx(30.0, abs=1e-12)
    assert np.all((comps.frequency >= 0.1) & (comps.frequency <= 5.0))
    dn = 1.0 / comps.period
    np.testing.assert_allclose(
        comps.amplitude, np.sqrt(2.0 * iso8608_psd(comps.frequency, 256e-6) * dn), rtol=EXACT
    )
    direct = np.cos(2.0 * np.pi * np.outer(x, comps.frequency) + comps.phase) @ comps.amplitude
    assert np.max(np.abs(r - direct)) <= 1e-10 * np.max(np.abs(direct))


def test_variance_equals_band_integral():
    # Over exactly one FFT period the sample variance equals sum(a_i^2 / 2) (Parseval;
    # rounding only -> 1e-10).  That sum discretises the band integral with bins of width
    # dn <= n_l / 50; for w = 2 the edge error is at most about dn / (2 n_l) = 1 %, so the
    # analytic integral Gd(n0) n0^2 (1/n_l - 1/n_u) must be matched within 2 %.
    dx = 0.05
    comps = roughness_components(0.0, 1.0, rng(5), road_class="C", dx=dx)
    x, r = generate_roughness(0.0, comps.period - dx, rng(5), road_class="C", dx=dx)
    assert x.size * dx == pytest.approx(comps.period, rel=EXACT)  # one period exactly
    assert np.var(r) == pytest.approx(np.sum(comps.amplitude**2) / 2.0, rel=1e-10)
    assert abs(np.mean(r)) <= 1e-12  # no DC component: zero mean without detrending
    reference = band_variance_w2(256e-6, 0.01, 10.0)
    assert np.var(r) == pytest.approx(reference, rel=0.02)  # measured: +0.05 %


def test_welch_psd_follows_iso_spectrum_in_mid_band():
    # Welch estimates (Hann, 2048-sample segments, 50 % overlap, ~127 segments per lane,
    # averaged over 2 independent lanes) have a standard error of ~7 % per frequency bin.
    # Mid-band [0.05, 5] cycles/m keeps clear of the band edges (0.01 and 10) by several
    # resolution bins (0.0098 cycles/m).  Checks:
    #  * mean ratio estimate / Gd over ~500 bins: standard error < 1 %, tolerance 5 %;
    #  * log-log slope vs -w = -2: tolerance 0.05 (measured ~0.002);
    #  * each octave's mean ratio within 20 % (the lowest octave has only ~5 bins,
    #    standard error ~4 %, so 20 % is ~5 sigma).
    dx = 0.05
    gd = ISO8608_CLASSES["B"]
    period = roughness_components(0.0, 1.0, rng(0), road_class="B", dx=dx).period
    profile = build_road_profile({"roughness": {"class": "B", "seed": 2024}}, 2, 0.0, period - dx, rng=None)
    f, p = signal.welch(profile.elevation, fs=1.0 / dx, nperseg=2048, axis=-1)
    p = p.mean(axis=0)
    mid = (f >= 0.05) & (f <= 5.0)
    ratio = p[mid] / iso8608_psd(f[mid], gd)
    assert ratio.mean() == pytest.approx(1.0, abs=0.05)
    slope = np.polyfit(np.log(f[mid]), np.log(p[mid]), 1)[0]
    assert slope == pytest.approx(-2.0, abs=0.05)
    edges = 0.05 * 2.0 ** np.arange(0, 7)
    for lo, hi in itertools.pairwise(edges):
        octave = (f[mid] >= lo) & (f[mid] < hi)
        assert ratio[octave].mean() == pytest.approx(1.0, abs=0.2), (lo, hi)


def test_generate_roughness_grid_and_gd_n0_alternative():
    # gd_n0 equal to the class value must give the identical realisation (same draws).
    x1, r1 = generate_roughness(0.0, 10.0, rng(3), road_class="d")
    _x2, r2 = generate_roughness(0.0, 10.0, rng(3), gd_n0=1024e-6)
    np.testing.assert_array_equal(r1, r2)
    assert x1.size == 201 and x1[-1] == pytest.approx(10.0, abs=1e-12)
    # A span that is not a multiple of dx is covered by one extra point.
    x3, _ = generate_roughness(0.0, 10.01, rng(3), road_class="A")
    assert x3.size == 202 and x3[-1] >= 10.01


# --------------------------------------------------------------------------- profile


def test_reproducibility_with_seed_and_rng():
    spec = {"roughness": {"class": "B", "seed": 7}}
    a = build_road_profile(spec, 2, -50.0, 80.0, rng=None)
    b = build_road_profile(spec, 2, -50.0, 80.0, rng=rng(99))  # seed overrides rng
    np.testing.assert_array_equal(a.elevation, b.elevation)
    c = build_road_profile({"roughness": {"class": "B", "seed": 8}}, 2, -50.0, 80.0, rng=None)
    assert not np.allclose(a.elevation, c.elevation)
    d = build_road_profile({"roughness": "B"}, 2, -50.0, 80.0, rng=rng(1))
    e = build_road_profile({"roughness": "b"}, 2, -50.0, 80.0, rng=rng(1))
    f = build_road_profile({"roughness": "B"}, 2, -50.0, 80.0, rng=rng(2))
    np.testing.assert_array_equal(d.elevation, e.elevation)
    assert not np.allclose(d.elevation, f.elevation)


def test_lanes_correlated():
    base = {"roughness": {"class": "C", "seed": 3}}
    same = build_road_profile({**base, "lanes_correlated": True}, 3, 0.0, 100.0, rng=None)
    indep = build_road_profile(base, 3, 0.0, 100.0, rng=None)
    assert same.n_lanes == 3 and indep.n_lanes == 3
    np.testing.assert_array_equal(same.elevation[0], same.elevation[1])
    np.testing.assert_array_equal(same.elevation[0], same.elevation[2])
    for i, j in [(0, 1), (0, 2), (1, 2)]:
        assert not np.allclose(indep.elevation[i], indep.elevation[j])
    # Lane 0 draws from the first spawned child in both cases (documented property).
    np.testing.assert_array_equal(same.elevation[0], indep.elevation[0])


def test_no_roughness_is_flat():
    for road in (None, {}, {"roughness": "none"}, {"roughness": None}):
        p = build_road_profile(road, 2, -10.0, 10.0, rng=None)
        assert p.elevation.shape == (2, 401) and p.dx == pytest.approx(0.05, rel=EXACT)
        assert np.all(p.elevation == 0.0)


def test_feature_shapes_at_known_points():
    # Hand-evaluated values of each formula; EXACT (a few float operations).
    x = np.array([0.0, 1.0, 1.5, 2.0, 3.0, 4.0])
    ramp = feature_elevation(x, {"kind": "ramp", "start": 1.0, "end": 3.0, "height": 0.02})
    np.testing.assert_allclose(ramp, [0, 0, 0.005, 0.01, 0.02, 0.02], rtol=EXACT, atol=EXACT)
    step = feature_elevation(x, {"kind": "step", "position": 2.0, "height": -0.01})
    np.testing.assert_array_equal(step, [0, 0, 0, -0.01, -0.01, -0.01])
    bump = feature_elevation(x, {"kind": "bump", "position": 2.0, "length": 2.0, "height": 0.04})
    # centre: h; quarter-length off centre: h/2; ends of the bump and beyond: 0.
    np.testing.assert_allclose(bump, [0, 0, 0.02, 0.04, 0, 0], rtol=EXACT, atol=EXACT)
    sine = feature_elevation(
        np.array([-1.0, 0.0, 0.355, 0.71, 1.065, 2.0, 2.1]),
        {"kind": "sine", "start": 0.0, "end": 2.0, "amplitude": 0.005, "wavelength": 1.42},
    )
    expected = [0, 0, 0.005, 0, -0.005, 0.005 * np.sin(2 * np.pi * 2.0 / 1.42), 0]
    np.testing.assert_allclose(sine, expected, rtol=EXACT, atol=EXACT)


def test_inline_profile_interpolation_offset_and_extend():
    feature = {"kind": "profile", "x": [0.0, 1.0, 3.0], "elevation": [0.0, 0.01, -0.01], "offset": 10.0}
    x = np.array([9.0, 10.0, 10.5, 12.0, 13.0, 14.0])
    # Linear interpolation by hand; zero outside the shifted range by default.
    np.testing.assert_allclose(
        feature_elevation(x, feature), [0, 0, 0.005, 0, -0.01, 0], rtol=EXACT, atol=EXACT
    )
    held = feature_elevation(x, {**feature, "extend": "hold"})
    np.testing.assert_allclose(held, [0, 0, 0.005, 0, -0.01, -0.01], rtol=EXACT, atol=EXACT)


def test_csv_profile_relative_to_base_dir(tmp_path):
    (tmp_path / "joint.csv").write_text("x, elevation\n0.0, 0.0\n0.5, 0.003\n1.0, 0.0\n")
    road = {"features": [{"kind": "profile", "file": "joint.csv", "offset": 20.0}]}
    p = build_road_profile(road, 1, 0.0, 40.0, rng=None, base_dir=tmp_path)
    # Triangle of height 3 mm between 20 and 21 m: hand values, EXACT.
    np.testing.assert_allclose(
        p.elevation_at(0, [19.0, 20.25, 20.5, 20.75, 22.0]),
        [0, 0.0015, 0.003, 0.0015, 0],
        rtol=EXACT,
        atol=EXACT,
    )


def test_feature_lanes_and_sum_with_roughness():
    rough = {"roughness": {"class": "A", "seed": 1}}
    bump = {"kind": "bump", "position": 5.0, "length": 1.0, "height": 0.03, "lanes": [1]}
    plain = build_road_profile(rough, 2, 0.0, 10.0, rng=None)
    with_bump = build_road_profile({**rough, "features": [bump]}, 2, 0.0, 10.0, rng=None)
    delta = with_bump.elevation - plain.elevation
    # Features are added on top of the unchanged roughness; only lane 1 gets the bump.
    np.testing.assert_array_equal(delta[0], 0.0)
    np.testing.assert_allclose(delta[1], feature_elevation(plain.x, bump), atol=EXACT)
    assert delta[1].max() == pytest.approx(0.03, rel=EXACT)


@pytest.mark.parametrize("patch", [0.25, 0.3, 0.33])
def test_smoothing_turns_step_into_ramp_of_patch_length(patch):
    # On the grid the step lies between 10.0 and 10.05 m (first sample >= 10.01 is 10.05),
    # i.e. at 10.025 m.  The patch average over [x - a/2, x + a/2] of that step is a linear
    # ramp of length a centred there; it holds at the grid points to rounding (EXACT).
    road = {"features": [{"kind": "step", "position": 10.01, "height": 0.02}], "tyre_patch_length": patch}
    p = build_road_profile(road, 1, 0.0, 20.0, rng=None)
    expected = 0.02 * np.clip((p.x - 10.025) / patch + 0.5, 0.0, 1.0)
    np.testing.assert_allclose(p.elevation[0], expected, rtol=0, atol=EXACT)
    # Samples strictly inside the ramp (rounding-level deviations from 0 and h excluded)
    # span less than a but more than a - 2 dx.
    inside = p.x[(p.elevation[0] > EXACT) & (p.elevation[0] < 0.02 - EXACT)]
    assert patch - 2 * p.dx < inside[-1] - inside[0] < patch


def test_smoothing_off_and_below_grid_spacing():
    step = {"features": [{"kind": "step", "position": 1.0, "height": 1.0}]}
    ref = build_road_profile(step, 1, 0.0, 2.0, rng=None).elevation
    for patch in (0, 0.0, 0.04):  # 0 = off; a patch shorter than dx cannot average
        p = build_road_profile({**step, "tyre_patch_length": patch}, 1, 0.0, 2.0, rng=None)
        np.testing.assert_array_equal(p.elevation, ref)


def test_elevation_and_slope_interpolation():
    x = np.linspace(0.0, 10.0, 101)
    e = np.vstack([x**2, np.sin(x)])
    p = RoadProfile(x=x, elevation=e)
    assert p.n_lanes == 2 and p.dx == pytest.approx(0.1, rel=EXACT)
    q = np.array([0.0, 0.05, 3.33, 9.99, 10.0])
    # np.interp is the independent linear-interpolation reference.
    np.testing.assert_allclose(p.elevation_at(0, q), np.interp(q, x, e[0]), rtol=1e-12)
    np.testing.assert_allclose(p.elevation_at(1, q), np.interp(q, x, e[1]), atol=1e-15)
    # Slope of the chord of x^2 over [x_i, x_i + dx] is x_i + x_{i+1}; at x = 10 the last
    # segment [9.9, 10] is used.
    np.testing.assert_allclose(
        p.slope_at(0, [0.05, 3.33, 9.99, 10.0]), [0.1, 3.3 + 3.4, 9.9 + 10.0, 9.9 + 10.0], rtol=1e-9
    )
    assert np.ndim(p.elevation_at(0, 2.0)) == 0
    with pytest.raises(ValueError, match="outside"):
        p.elevation_at(0, [10.5])
    with pytest.raises(IndexError):
        p.slope_at(2, [1.0])
    with pytest.raises(ValueError):
        p.elevation[0, 0] = 1.0  # read-only: frozen means frozen


# --------------------------------------------------------------------------- errors


def _feature(**kw):
    return {"features": [kw]}


BAD_ROADS = [
    ({"roughness": "Z"}, "road.roughness", "class letter A to H"),
    ({"roughness": {"class": "Q"}}, "road.roughness.class", "A to H"),
    ({"roughness": {"class": "A", "gd_n0": 1e-5}}, "road.roughness.class", "exactly one"),
    ({"roughness": {"class": "A", "band": [10, 0.01]}}, "road.roughness.band", "increasing"),
    ({"roughness": {"class": "A", "band": [0.01]}}, "road.roughness.band", "two increasing"),
    ({"roughness": {"class": "A", "band": [-1, 10]}}, "road.roughness.band[0]", "positive"),
    ({"roughness": {"class": "A", "band": [0.01, 20]}}, "road.roughness.band", "Nyquist"),
    ({"roughness": {"gd_n0": float("nan")}}, "road.roughness.gd_n0", "positive number"),
    ({"roughness": {"class": "A", "seed": -1}}, "road.roughness.seed", "non-negative integer"),
    ({"roughness": {"class": "A", "sead": 1}}, "road.roughness.sead", "unknown key"),
    ({"roughnes": "A"}, "road.roughnes", "unknown key"),
    ({"grid_spacing": 0}, "road.grid_spacing", "positive number"),
    ({"tyre_patch_length": -0.2}, "road.tyre_patch_length", "non-negative number"),
    ({"lanes_correlated": "yes"}, "road.lanes_correlated", "true or false"),
    ({"features": {"kind": "step"}}, "road.features", "list of feature"),
    (_feature(kind="pothole"), r"road.features[0].kind", "expected one of"),
    (_feature(position=1.0), r"road.features[0].kind", "missing"),
    (
        _feature(kind="bump", position=1.0, length=0.0, height=0.01),
        "road.features[0].length",
        "positive number [m], got 0.0",
    ),
    (_feature(kind="ramp", start=2.0, end=2.0, height=0.01), "road.features[0].end", "greater than start"),
    (_feature(kind="sine", start=0.0, end=5.0, amplitude=0.005), "road.features[0].wavelength", "missing"),
    (_feature(kind="step", position=1.0, height=float("inf")), "road.features[0].height", "finite number"),
    (_feature(kind="step", position="5e-3", height=0.01), "road.features[0].position", "5.0e-3"),
    (_feature(kind="step", position=1.0, height=0.01, depth=2), "road.features[0].depth", "unknown key"),
    (
        _feature(kind="step", position=1.0, height=0.01, lanes=[2]),
        "road.features[0].lanes[0]",
        "lane indices 0 to 1",
    ),
    (
        _feature(kind="profile", x=[0.0, 2.0, 1.0], elevation=[0, 0, 0]),
        "road.features[0].x",
        "strictly increasing",
    ),
    (_feature(kind="profile", x=[0.0, 1.0], elevation=[0.0]), "road.features[0].x", "equal numbers"),
    (_feature(kind="profile"), "road.features[0]", "either 'file'"),
    (_feature(kind="profile", file="nowhere.csv"), "road.features[0].file", "not found"),
    (
        _feature(kind="profile", x=[0, 1], elevation=[0, 0], extend="mirror"),
        "road.features[0].extend",
        "'zero' or 'hold'",
    ),
]


@pytest.mark.parametrize("road, key, text", BAD_ROADS)
def test_errors_name_the_key(road, key, text):
    with pytest.raises(ScenarioError, match=re.escape(text)) as info:
        build_road_profile(road, 2, -10.0, 40.0, rng=rng())
    assert info.value.key == key


@pytest.mark.parametrize(
    "content, text",
    [
        ("x,height\n0,0\n1,0\n", "lacks column(s) elevation"),
        ("0,0\n1,0.01\n2,0\n", "header row"),
        ("x,elevation\n0,0\n2,0.01\n1,0\n", "strictly increasing"),
        ("x,elevation\n0,0\n1,abc\n", "non-numeric"),
        ("", "empty"),
    ],
)
def test_csv_errors_name_the_key(tmp_path, content, text):
    (tmp_path / "p.csv").write_text(content)
    road = {
        "features": [
            {"kind": "step", "position": 0.0, "height": 0.0},
            {"kind": "profile", "file": str(tmp_path / "p.csv")},
        ]
    }
    with pytest.raises(ScenarioError, match=re.escape(text)) as info:
        build_road_profile(road, 1, 0.0, 10.0, rng=None)
    assert info.value.key == "road.features[1].file"


def test_generate_roughness_argument_errors():
    with pytest.raises(ScenarioError, match="exactly one"):
        generate_roughness(0.0, 10.0, rng())
    with pytest.raises(ScenarioError, match="exactly one"):
        generate_roughness(0.0, 10.0, rng(), road_class="A", gd_n0=1e-5)
    with pytest.raises(ScenarioError, match=re.escape("x_end: expected a number greater")):
        generate_roughness(10.0, 10.0, rng(), road_class="A")
    with pytest.raises(ScenarioError, match=re.escape("dx: expected a positive number [m]")):
        generate_roughness(0.0, 10.0, rng(), road_class="A", dx=-0.1)
    with pytest.raises(ScenarioError, match=r"numpy\.random\.Generator"):
        generate_roughness(0.0, 10.0, 42, road_class="A")
    with pytest.raises(ScenarioError, match="rng"):
        build_road_profile({"roughness": "A"}, 1, 0.0, 10.0, rng=None)
