"""Design-code dynamic amplification provisions against values worked out by hand."""

import math

import numpy as np
import pytest

from bridgevbi.bridge.beam import beam_modal_model
from bridgevbi.errors import ScenarioError
from bridgevbi.study import codes
from bridgevbi.study.codes import (
    CODE_PROVISIONS,
    aashto_lrfd_daf,
    chbdc_daf,
    code_comparison_rows,
    eurocode_daf,
    eurocode_expansion_joint_factor,
    jtg_d60_daf,
    ontario_daf,
    simply_supported_fundamental_frequency,
)

# ----------------------------------------------------------------------------- AASHTO LRFD


@pytest.mark.parametrize(
    "limit_state, component, expected",
    [
        ("strength", "other", 1.33),
        ("service", "other", 1.33),
        ("extreme_event", "other", 1.33),
        ("fatigue", "other", 1.15),
        ("fracture", "other", 1.15),
        ("Fatigue and fracture", "other", 1.15),
        ("strength", "deck_joint", 1.75),
        ("fatigue", "deck joint", 1.75),
    ],
)
def test_aashto_table_3_6_2_1_1(limit_state, component, expected):
    assert aashto_lrfd_daf(limit_state, component) == pytest.approx(expected, abs=1e-12)


def test_aashto_default_is_strength():
    assert aashto_lrfd_daf() == pytest.approx(1.33)


def test_aashto_buried_component():
    # IM = 33 (1 - 0.125 D_E[ft]): 33 % at the surface, 16.5 % at 4 ft, 0 from 8 ft on.
    assert aashto_lrfd_daf(burial_depth=0.0) == pytest.approx(1.33)
    assert aashto_lrfd_daf(burial_depth=4 * 0.3048) == pytest.approx(1.165)
    assert aashto_lrfd_daf(burial_depth=8 * 0.3048) == pytest.approx(1.0)
    assert aashto_lrfd_daf(burial_depth=5.0) == 1.0


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"limit_state": "ultimate"}, "limit_state"),
        ({"component": "bearing"}, "component"),
        ({"burial_depth": -1.0}, "burial_depth"),
        ({"burial_depth": float("nan")}, "burial_depth"),
        ({"component": "deck_joint", "burial_depth": 1.0}, "burial_depth"),
    ],
)
def test_aashto_rejects_bad_input(kwargs, key):
    with pytest.raises(ScenarioError) as err:
        aashto_lrfd_daf(**kwargs)
    assert err.value.key == key


# ----------------------------------------------------------------------------- Eurocode


def test_eurocode_expansion_joint_factor():
    # 1.30 (1 - D/26) >= 1: 1.30 at the joint, 1.15 at 3 m, 1 from 6 m on.
    assert eurocode_expansion_joint_factor(0.0) == pytest.approx(1.30)
    assert eurocode_expansion_joint_factor(3.0) == pytest.approx(1.30 * (1 - 3 / 26))
    assert eurocode_expansion_joint_factor(3.0) == pytest.approx(1.15)
    assert eurocode_expansion_joint_factor(6.0) == pytest.approx(1.0)
    assert eurocode_expansion_joint_factor(10.0) == 1.0
    d = np.array([0.0, 6.0, 20.0])
    np.testing.assert_allclose(eurocode_expansion_joint_factor(d), [1.3, 1.0, 1.0])


def test_eurocode_annex_b_factor():
    assert eurocode_daf() == pytest.approx(1.2)
    assert eurocode_daf("good") == pytest.approx(1.2)
    assert eurocode_daf("medium") == pytest.approx(1.4)
    assert eurocode_daf("good", distance_to_expansion_joint=0.0) == pytest.approx(1.56)
    assert eurocode_daf("medium", distance_to_expansion_joint=0.0) == pytest.approx(1.82)
    assert eurocode_daf("good", distance_to_expansion_joint=7.0) == pytest.approx(1.2)


def test_eurocode_rejects_bad_input():
    with pytest.raises(ScenarioError) as err:
        eurocode_daf("poor")
    assert err.value.key == "roughness"
    with pytest.raises(ScenarioError) as err:
        eurocode_expansion_joint_factor(-0.5)
    assert err.value.key == "distance_to_expansion_joint"


# ----------------------------------------------------------------------------- JTG D60-2015


def test_jtg_branches_by_hand():
    # 1.5 Hz: 1 + 0.1767 ln 1.5 - 0.0157 = 1 + 0.0716457 - 0.0157 = 1.0559457
    assert jtg_d60_daf(1.5) == pytest.approx(1.0559457, abs=1e-7)
    # 5 Hz: 1 + 0.1767 * 1.6094379 - 0.0157 = 1.2686877
    assert jtg_d60_daf(5.0) == pytest.approx(1.2686877, abs=1e-7)
    # 14 Hz: 1 + 0.1767 * 2.6390573 - 0.0157 = 1.4506214
    assert jtg_d60_daf(14.0) == pytest.approx(1.4506214, abs=1e-7)
    assert jtg_d60_daf(0.8) == pytest.approx(1.05)
    assert jtg_d60_daf(1.4999) == pytest.approx(1.05)
    assert jtg_d60_daf(14.0001) == pytest.approx(1.45)
    assert jtg_d60_daf(50.0) == pytest.approx(1.45)


def test_jtg_branches_meet_within_rounding():
    jump_low = jtg_d60_daf(1.5) - jtg_d60_daf(1.5 - 1e-9)
    jump_high = jtg_d60_daf(14.0) - jtg_d60_daf(14.0 + 1e-9)
    assert jump_low == pytest.approx(0.1767 * math.log(1.5) - 0.0157 - 0.05)
    assert 0.0059 < jump_low < 0.0060
    assert jump_high == pytest.approx(0.1767 * math.log(14.0) - 0.0157 - 0.45)
    assert 0.0006 < jump_high < 0.0007


def test_jtg_vectorised_and_monotone_inside():
    f = np.array([[1.0, 1.5], [3.0, 20.0]])
    out = jtg_d60_daf(f)
    assert out.shape == f.shape
    np.testing.assert_allclose(out, [[1.05, 1.0559457], [1.1784248, 1.45]], atol=1e-7)
    inner = jtg_d60_daf(np.linspace(1.5, 14.0, 50))
    assert np.all(np.diff(inner) > 0)
    assert isinstance(jtg_d60_daf(3.0), float)


@pytest.mark.parametrize("bad", [0.0, -2.0, float("nan"), float("inf"), "fast", [], [3.0, -1.0]])
def test_jtg_rejects_bad_frequency(bad):
    with pytest.raises(ScenarioError) as err:
        jtg_d60_daf(bad)
    assert err.value.key == "fundamental_frequency"
    assert isinstance(err.value, ValueError)


# ----------------------------------------------------------------------------- Ontario / CSA S6


@pytest.mark.parametrize("n_axles, expected", [(1, 1.40), (2, 1.30), (3, 1.25), (7, 1.25), (2.0, 1.30)])
def test_chbdc_by_axles(n_axles, expected):
    assert chbdc_daf(n_axles) == pytest.approx(expected)


def test_chbdc_deck_joint():
    assert chbdc_daf(1, deck_joint=True) == pytest.approx(1.50)
    assert chbdc_daf(4, deck_joint=True) == pytest.approx(1.50)


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, "two", None])
def test_chbdc_rejects_bad_axle_count(bad):
    with pytest.raises(ScenarioError) as err:
        chbdc_daf(bad)
    assert err.value.key == "n_axles"


@pytest.mark.parametrize(
    "f, expected",
    [
        (0.5, 1.20),
        (1.0, 1.20),
        (1.75, 1.30),
        (2.5, 1.40),
        (3.5, 1.40),
        (4.5, 1.40),
        (5.25, 1.30),
        (6.0, 1.20),
        (12.0, 1.20),
    ],
)
def test_ontario_1983_curve_at_breakpoints(f, expected):
    assert ontario_daf(f) == pytest.approx(expected, abs=1e-12)


def test_ontario_vectorised_and_axle_rule():
    f = np.array([1.0, 2.5, 6.0])
    np.testing.assert_allclose(ontario_daf(f), [1.2, 1.4, 1.2])
    np.testing.assert_allclose(ontario_daf(f, n_axles=1), [1.4, 1.4, 1.4])
    assert ontario_daf(3.0, n_axles=3) == pytest.approx(1.25)
    with pytest.raises(ScenarioError):
        ontario_daf(0.0)
    with pytest.raises(ScenarioError):
        ontario_daf(3.0, n_axles=0)


def test_ontario_curve_is_continuous():
    f = np.linspace(0.1, 10.0, 2001)
    assert np.max(np.abs(np.diff(ontario_daf(f)))) < 1e-3
    assert ontario_daf(f).min() == pytest.approx(1.2)
    assert ontario_daf(f).max() == pytest.approx(1.4)


# ----------------------------------------------------------------------------- frequency helper


def test_simply_supported_frequency_by_hand():
    # pi / (2 * 20^2) * sqrt(5e9 / 4000) = 0.00392699 * 1118.034 = 4.390509 Hz
    assert simply_supported_fundamental_frequency(20.0, 5e9, 4000.0) == pytest.approx(4.390509, rel=1e-6)
    spans = np.array([10.0, 20.0, 40.0])
    f = simply_supported_fundamental_frequency(spans, 5e9, 4000.0)
    np.testing.assert_allclose(f[:-1] / f[1:], 4.0)  # f ~ 1/L^2


def test_simply_supported_frequency_matches_beam_model():
    model = beam_modal_model([25.0], 8e9, 6000.0, n_modes=1, influence_lines=False)
    assert model.frequency[0] == pytest.approx(
        simply_supported_fundamental_frequency(25.0, 8e9, 6000.0), rel=1e-5
    )


@pytest.mark.parametrize(
    "args, key",
    [
        ((0.0, 5e9, 4000.0), "span"),
        ((20.0, -5e9, 4000.0), "flexural_rigidity"),
        ((20.0, 5e9, float("nan")), "mass_per_length"),
    ],
)
def test_simply_supported_frequency_rejects_bad_input(args, key):
    with pytest.raises(ScenarioError) as err:
        simply_supported_fundamental_frequency(*args)
    assert err.value.key == key


# ----------------------------------------------------------------------------- comparison table


def test_code_provisions_table():
    assert len(CODE_PROVISIONS) >= 4
    for name, provision in CODE_PROVISIONS.items():
        function, formula, source = provision  # a (function, formula, source) triple
        assert callable(function)
        assert formula and source
        value = function(fundamental_frequency=3.0, n_axles=2, roughness="good")
        assert 1.0 <= value <= 2.0, name
    families = " ".join(CODE_PROVISIONS)
    for code in ("AASHTO", "Eurocode", "JTG", "OHBDC"):
        assert code in families


def test_code_comparison_rows_structure_and_values():
    rows = code_comparison_rows(4.0, 1.2, n_axles=2)
    assert [r["code"] for r in rows] == list(CODE_PROVISIONS)
    keys = {"code", "formula", "source", "inputs", "code_daf", "simulated_daf", "ratio"}
    for row in rows:
        assert set(row) == keys
        assert row["simulated_daf"] == 1.2
        assert row["ratio"] == pytest.approx(row["simulated_daf"] / row["code_daf"])
        assert isinstance(row["code_daf"], float)
    by_code = {r["code"]: r["code_daf"] for r in rows}
    assert by_code["AASHTO LRFD"] == pytest.approx(1.33)
    assert by_code["AASHTO LRFD (fatigue)"] == pytest.approx(1.15)
    assert by_code["Eurocode EN 1991-2"] == pytest.approx(1.2)
    assert by_code["JTG D60-2015"] == pytest.approx(1 + 0.1767 * math.log(4.0) - 0.0157)
    assert by_code["OHBDC 1983"] == pytest.approx(1.4)
    assert by_code["CSA S6 (CHBDC)"] == pytest.approx(1.30)


def test_code_comparison_rows_options():
    rows = code_comparison_rows(
        2.0, 1.1, provisions=["JTG D60-2015", "Eurocode EN 1991-2"], roughness="medium"
    )
    assert [r["code"] for r in rows] == ["JTG D60-2015", "Eurocode EN 1991-2"]
    assert rows[1]["code_daf"] == pytest.approx(1.4)
    assert "f = 2 Hz" in rows[0]["inputs"]


@pytest.mark.parametrize(
    "args, kwargs, key",
    [
        ((0.0, 1.2), {}, "fundamental_frequency"),
        (([3.0, 4.0], 1.2), {}, "fundamental_frequency"),
        ((3.0, -1.0), {}, "simulated_characteristic_daf"),
        ((3.0, 1.2), {"n_axles": 0}, "n_axles"),
        ((3.0, 1.2), {"roughness": "bad"}, "roughness"),
        ((3.0, 1.2), {"provisions": ["BS 5400"]}, "provisions"),
    ],
)
def test_code_comparison_rows_rejects_bad_input(args, kwargs, key):
    with pytest.raises(ScenarioError) as err:
        code_comparison_rows(*args, **kwargs)
    assert err.value.key == key


def test_module_docstring_names_clauses():
    doc = codes.__doc__
    for text in ("3.6.2.1", "4.6.1(6)", "Annex B", "4.3.2", "3.8.4.5", "1983"):
        assert text in doc
