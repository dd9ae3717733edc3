"""One event reduced to one study sample: values against the event dataset itself."""

import json

import numpy as np
import pytest
from inputs import QUARTER_CAR

import bridgevbi
from bridgevbi.study import select_time_history, summarize_event
from bridgevbi.study.summary import SUMMARY_VARIABLES

G = 9.81


def scenario(vehicles, spans=(20.0,), roughness="B"):
    return {
        "bridge": {
            "spans": list(spans),
            "flexural_rigidity": 5e9,
            "mass_per_length": 1e4,
            "modes": 4,
            "damping_ratio": 0.02,
        },
        "vehicles": vehicles,
        "road": {"approach_length": 10.0, "roughness": roughness},
        "solver": {"time_step": 0.01},
    }


@pytest.fixture(scope="module")
def event():
    sc = scenario([{"model": "quarter_car", "parameters": QUARTER_CAR, "speed": 18.0, "position": -10.0}])
    return bridgevbi.simulate(sc, rng=np.random.default_rng(7))


def test_peaks_extremes_and_daf_match_the_event(event):
    s = summarize_event(event)
    d, sd = event.displacement.values, event.static_displacement.values
    m, sm = event.bending_moment.values, event.static_bending_moment.values
    np.testing.assert_array_equal(s.station.values, event.station.values)
    np.testing.assert_array_equal(s.peak_displacement.values, np.abs(d).max(axis=0))
    np.testing.assert_array_equal(s.peak_static_displacement.values, np.abs(sd).max(axis=0))
    np.testing.assert_array_equal(s.min_displacement.values, d.min(axis=0))
    np.testing.assert_array_equal(s.peak_bending_moment.values, np.abs(m).max(axis=0))
    np.testing.assert_array_equal(s.peak_static_bending_moment.values, np.abs(sm).max(axis=0))
    np.testing.assert_array_equal(s.max_bending_moment.values, m.max(axis=0))
    np.testing.assert_allclose(s.daf_displacement.values, np.abs(d).max(0) / np.abs(sd).max(0), rtol=1e-12)
    np.testing.assert_allclose(s.daf_bending_moment.values, np.abs(m).max(0) / np.abs(sm).max(0), rtol=1e-12)
    # a single downward load: the deck deflects downward (negative) and sags (positive moment)
    assert (s.min_displacement < 0).all() and (s.max_bending_moment > 0).all()
    # class-B roughness under a quarter car amplifies the response a little
    assert 0.9 < float(s.daf_displacement[0]) < 1.5


def test_event_scalars(event):
    s = summarize_event(event)
    assert s.n_vehicles.item() == 1
    assert s.max_vehicles_on_deck.item() == 1
    np.testing.assert_allclose(s.total_weight.item(), (9000.0 + 1000.0) * G, rtol=1e-12)
    np.testing.assert_allclose(s.mean_speed.item(), 18.0, rtol=1e-9)
    assert s.n_steps.item() == event.sizes["time"]
    assert s.time_step.item() == pytest.approx(0.01)
    assert s.solver_wall_time_s.item() == event.attrs["solver_wall_time_s"]
    assert s.contact_loss.dtype == bool and s.contact_loss.item() == bool(event.contact_loss.any())


def test_units_and_descriptions(event):
    s = summarize_event(event)
    for name, (units, long_name) in SUMMARY_VARIABLES.items():
        assert s[name].attrs == {"units": units, "long_name": long_name}, name


def test_metadata_become_scalar_variables(event):
    md = {
        "event_type": "single",
        "road_class": "B",
        "seed": 12,
        "speed_band": "15-20",
        "bridge_id": "ss20",
        "busy": False,
        "mean_speed": 18.5,
    }
    s = summarize_event(event, md)
    assert s.event_type.item() == "single" and s.seed.item() == 12 and s.busy.item() is False
    assert s.seed.dims == () and s.seed.dtype == np.int64
    assert s.mean_speed.item() == 18.5  # the sampler's value replaces the inferred one
    with pytest.raises(ValueError, match="peak_displacement"):
        summarize_event(event, {"peak_displacement": 1.0})
    with pytest.raises(ValueError, match="station"):
        summarize_event(event, {"station": "A"})
    with pytest.raises(TypeError, match="metadata\\['speeds'\\]"):
        summarize_event(event, {"speeds": [1.0, 2.0]})


def test_vehicles_on_deck_and_weight_of_several_vehicles():
    force = {"model": "moving_force", "parameters": {"load": 1.0e5}, "speed": 20.0}
    close = scenario([{**force, "position": -10.0}, {**force, "position": -25.0}], roughness="none")
    far = scenario([{**force, "position": -10.0}, {**force, "position": -40.0}], roughness="none")
    s_close = summarize_event(bridgevbi.simulate(close))
    s_far = summarize_event(bridgevbi.simulate(far))
    # 15 m apart on a 20 m deck: both on it at once; 30 m apart: never
    assert s_close.max_vehicles_on_deck.item() == 2
    assert s_far.max_vehicles_on_deck.item() == 1
    assert s_close.n_vehicles.item() == 2 and s_close.total_weight.item() == pytest.approx(2.0e5)
    assert not s_close.contact_loss.item()


def test_deck_extent_given_or_unknown(event):
    assert summarize_event(event, deck=(30.0, 40.0)).max_vehicles_on_deck.item() == 0
    no_spans = event.copy()
    sc = json.loads(no_spans.attrs["scenario"])
    sc["bridge"] = {"modal_file": "modes.nc"}
    no_spans.attrs["scenario"] = json.dumps(sc)
    # the deck extent written by simulate() is used when present ...
    assert summarize_event(no_spans).max_vehicles_on_deck.item() == 1
    # ... and without it (and without spans) the count is unknown
    del no_spans.attrs["deck_start"], no_spans.attrs["deck_end"]
    assert summarize_event(no_spans).max_vehicles_on_deck.item() == -1


def test_two_spans_give_one_value_per_station():
    sc = scenario(
        [{"model": "moving_force", "parameters": {"load": 1.0e5}, "speed": 20.0, "position": -10.0}],
        spans=(20.0, 20.0),
        roughness="none",
    )
    ev = bridgevbi.simulate(sc)
    s = summarize_event(ev)
    np.testing.assert_array_equal(s.station.values, [10.0, 30.0])
    np.testing.assert_array_equal(s.peak_bending_moment.values, np.abs(ev.bending_moment.values).max(0))
    # a moving force has no dynamics of its own, but the deck does: DAF near 1
    assert np.all(np.abs(s.daf_displacement.values - 1.0) < 0.3)


def test_select_time_history(event):
    h = select_time_history(event)
    for name in ("displacement", "bending_moment", "static_displacement", "static_bending_moment"):
        np.testing.assert_array_equal(h[name].values, event[name].values)
        assert h[name].attrs["units"] == event[name].attrs["units"]
    assert "contact_force" not in h and h.attrs["time_step_s"] == event.attrs["time_step_s"]
    assert select_time_history(event, stations=10.0 + 1e-9).sizes["station"] == 1
    with pytest.raises(ValueError, match="stations"):
        select_time_history(event, stations=[3.0])
