"""Self-checks of the independent reference solutions in ``references.py``.

Each reference is checked against a closed-form/published value or against a
second, independent numerical method.  Nothing here imports ``bridgevbi``.
"""

import numpy as np
import pytest
from references import (
    GRAVITY,
    continuous_beam_frequencies,
    fryba_moving_force_displacement,
    fryba_speed_parameter,
    influence_line_closed_form_simply_supported,
    influence_line_pycba,
    simply_supported_frequencies,
    sprung_mass_on_beam,
    static_midspan_deflection_point_load,
)
from scipy.integrate import solve_ivp
from scipy.linalg import eigh
from scipy.optimize import brentq

# Yang & Yau (1997) benchmark beam / vehicle
YY = dict(
    length=25.0,
    flexural_rigidity=2.87e9 * 2.9,  # E I [N m^2]
    mass_per_length=2303.0,
    sprung_mass=5750.0,
    stiffness=1595e3,
    damping=0.0,
    speed=100.0 / 3.6,
)
BEAM = dict(
    length=YY["length"], flexural_rigidity=YY["flexural_rigidity"], mass_per_length=YY["mass_per_length"]
)


def _speed_for_alpha(alpha, L=BEAM["length"], EI=BEAM["flexural_rigidity"], m=BEAM["mass_per_length"]):
    f1 = simply_supported_frequencies(L, EI, m, 1) / (2 * np.pi)
    return alpha * 2.0 * f1 * L


# ---------------------------------------------------------------------------
# Fryba moving force
# ---------------------------------------------------------------------------
def test_speed_parameter_and_f1():
    L, EI, m = BEAM["length"], BEAM["flexural_rigidity"], BEAM["mass_per_length"]
    f1 = np.pi / (2 * L**2) * np.sqrt(EI / m)
    assert simply_supported_frequencies(L, EI, m, 1) / (2 * np.pi) == pytest.approx(f1, rel=1e-14)
    assert f1 == pytest.approx(4.7779, abs=1e-4)  # Yang-Yau beam
    v = YY["speed"]
    alpha = fryba_speed_parameter(L, EI, m, v)
    assert alpha == pytest.approx(v / (2 * f1 * L), rel=1e-14)
    assert alpha == pytest.approx(np.pi * v / (2 * np.pi * f1 * L), rel=1e-14)


def test_fryba_static_limit():
    """v -> 0: midspan deflection equals the static value for every load position
    (Roark table 8.1 case 1e: w(L/2) = -P a (3L^2 - 4a^2)/(48 EI), a <= L/2).
    At alpha = 1e-4 the dynamic part is O(alpha) -> tolerance 1e-5."""
    L, EI, m = BEAM["length"], BEAM["flexural_rigidity"], BEAM["mass_per_length"]
    P = 1.0e5
    v = _speed_for_alpha(1e-4)
    a = np.linspace(0.05, 0.95, 19) * L
    w = fryba_moving_force_displacement(L / 2, a / v, L, EI, m, v, P, n_terms=400)
    aa = np.minimum(a, L - a)
    w_static = -P * aa * (3 * L**2 - 4 * aa**2) / (48 * EI)
    np.testing.assert_allclose(w, w_static, rtol=1e-5)
    w_mid = fryba_moving_force_displacement(L / 2, [L / (2 * v)], L, EI, m, v, P, n_terms=400)
    assert w_mid[0] == pytest.approx(-static_midspan_deflection_point_load(L, EI, P), rel=1e-5)


def test_fryba_critical_speed_exit_value_exact():
    """alpha = 1 (resonance of mode 1, exact limit used): at t = L/v every term
    n >= 2 vanishes (sin n pi = sin n^2 pi = 0), leaving
    w(L/2, L/v) = -P L^3/(pi^3 EI) = -(48/pi^3) P L^3/(48 EI) (Fryba 1972, §1.3.2,
    undamped series evaluated at t = L/v)."""
    L, EI, m = BEAM["length"], BEAM["flexural_rigidity"], BEAM["mass_per_length"]
    P = 1.0
    v = _speed_for_alpha(1.0)
    w = fryba_moving_force_displacement(L / 2, [L / v], L, EI, m, v, P)
    assert w[0] == pytest.approx(-P * L**3 / (np.pi**3 * EI), rel=1e-10)
    # continuity across the resonance (no 0/0)
    t = np.linspace(0, 3 * L / v, 301)
    w0 = fryba_moving_force_displacement(L / 2, t, L, EI, m, v, P)
    for eps in (1e-9, -1e-9, 1e-6):
        w1 = fryba_moving_force_displacement(L / 2, t, L, EI, m, v * (1 + eps), P)
        assert np.max(np.abs(w1 - w0)) < 20 * abs(eps) * np.max(np.abs(w0))


@pytest.mark.parametrize("j", [2, 3, 5])
def test_fryba_zero_at_exit_for_alpha_one_over_integer(j):
    """alpha = 1/j: sin(n pi) = sin(n^2 j pi) = 0, so the undamped beam is
    exactly undeformed when the force leaves (Fryba 1972 §1.3.2
    undamped series at t = L/v)."""
    L, EI, m = BEAM["length"], BEAM["flexural_rigidity"], BEAM["mass_per_length"]
    v = _speed_for_alpha(1.0 / j)
    x = np.linspace(0, L, 11)
    w = fryba_moving_force_displacement(x, [L / v], L, EI, m, v, 1.0)
    w_ref = static_midspan_deflection_point_load(L, EI, 1.0)
    assert w.shape == (11, 1)
    assert np.max(np.abs(w)) < 1e-11 * w_ref


@pytest.mark.parametrize("alpha", [0.25, 0.5, 1.0, 1.5])
@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_fryba_against_numerical_integration(alpha, zeta):
    """Closed form vs solve_ivp(DOP853, rtol 1e-11) of the same 5 modal
    equations, force on (0..L/v) then free vibration to L/v + 2/f1.
    Tolerance 1e-7 of the peak deflection."""
    L, EI, m = BEAM["length"], BEAM["flexural_rigidity"], BEAM["mass_per_length"]
    P, N = 1.0e5, 5
    v = _speed_for_alpha(alpha)
    T = L / v
    n = np.arange(1, N + 1)
    om = simply_supported_frequencies(L, EI, m, n)
    f1 = om[0] / (2 * np.pi)

    def rhs(t, y):
        q, qd = y[:N], y[N:]
        f = -2 * P / (m * L) * np.sin(n * np.pi * v * t / L) if t <= T else 0.0
        return np.concatenate([qd, f - 2 * zeta * om * qd - om**2 * q])

    t = np.linspace(0, T + 2 / f1, 801)
    s1 = solve_ivp(rhs, (0, T), np.zeros(2 * N), method="DOP853", rtol=1e-11, atol=1e-16, dense_output=True)
    s2 = solve_ivp(rhs, (T, t[-1]), s1.y[:, -1], method="DOP853", rtol=1e-11, atol=1e-16, dense_output=True)
    Y = np.where(t <= T, s1.sol(np.minimum(t, T)), s2.sol(np.maximum(t, T)))
    for x in (L / 2, 0.3 * L):
        w_num = np.sin(n * np.pi * x / L) @ Y[:N]
        w_cf = fryba_moving_force_displacement(x, t, L, EI, m, v, P, n_terms=N, damping_ratio=zeta)
        assert np.max(np.abs(w_cf - w_num)) < 1e-7 * np.max(np.abs(w_num))


def test_fryba_damped_branch_matches_undamped_branch():
    """zeta = 1e-14 uses the complex Duhamel form, zeta = 0 the real sinc form:
    two independent closed forms, including the resonant alpha = 1."""
    L, EI, m = BEAM["length"], BEAM["flexural_rigidity"], BEAM["mass_per_length"]
    for alpha in (0.3, 1.0, 2.0):
        v = _speed_for_alpha(alpha)
        t = np.linspace(0, 3 * L / v, 500)
        a = fryba_moving_force_displacement(0.4 * L, t, L, EI, m, v, 1.0, n_terms=50)
        b = fryba_moving_force_displacement(0.4 * L, t, L, EI, m, v, 1.0, n_terms=50, damping_ratio=1e-14)
        assert np.max(np.abs(a - b)) < 1e-10 * np.max(np.abs(a))


def test_fryba_dynamic_amplification():
    """Midspan dynamic coefficient delta = max|w(L/2,t)| / (P L^3/48EI) while
    the force is on the beam.  Fryba (1972) ch. 1 (graphs of delta vs alpha):
    delta ~ 1.7 for alpha ~ 0.5-0.7 is the maximum; at alpha = 1 the maximum
    occurs at t = L/v and equals 48/pi^3 = 1.548 (see the exact test above).
    Values from this implementation: delta(0.5) = 1.7054,
    max delta = 1.7317 at alpha = 0.617 (tolerances 1e-3)."""
    L, EI, m = BEAM["length"], BEAM["flexural_rigidity"], BEAM["mass_per_length"]
    w0 = static_midspan_deflection_point_load(L, EI, 1.0)

    def delta(alpha):
        v = _speed_for_alpha(alpha)
        t = np.linspace(0, L / v, 4001)
        return -fryba_moving_force_displacement(L / 2, t, L, EI, m, v, 1.0, n_terms=60).min() / w0

    assert delta(0.5) == pytest.approx(1.7054, abs=1e-3)
    assert delta(0.617) == pytest.approx(1.7317, abs=1e-3)
    assert delta(1.0) == pytest.approx(48 / np.pi**3, abs=1e-6)
    alphas = np.linspace(0.05, 2.0, 40)
    d = np.array([delta(a) for a in alphas])
    assert 0.55 <= alphas[np.argmax(d)] <= 0.7
    assert d.max() < 1.733


# ---------------------------------------------------------------------------
# Sprung mass (Yang & Yau 1997)
# ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def yy20():
    return sprung_mass_on_beam(**YY, n_modes=20)


def test_sprung_mass_yang_yau_case(yy20):
    r = yy20
    assert r["beam_frequencies_hz"][0] == pytest.approx(4.7779, abs=1e-4)
    assert r["vehicle_frequency_hz"] == pytest.approx(2.65, abs=5e-3)  # Yang & Yau 1997
    assert r["time"][-1] == pytest.approx(YY["length"] / YY["speed"], rel=1e-14)
    assert r["time"].size == 2001
    # initial state: static equilibrium, contact force = weight
    assert r["contact_force"][0] == pytest.approx(YY["sprung_mass"] * GRAVITY, rel=1e-12)
    assert r["mass_displacement"][0] == 0.0
    # peak midspan deflection (this implementation: -2.4073 mm at t = 0.371 s);
    # static deflection under m_v g at midspan is 2.206 mm.
    i = np.argmin(r["midspan_displacement"])
    assert r["midspan_displacement"][i] == pytest.approx(-2.4073e-3, abs=2e-7)
    assert r["time"][i] == pytest.approx(0.371, abs=2e-3)
    w_static = static_midspan_deflection_point_load(
        YY["length"], YY["flexural_rigidity"], YY["sprung_mass"] * GRAVITY
    )
    assert 1.0 < -r["midspan_displacement"][i] / w_static < 1.15


def test_sprung_mass_mode_convergence(yy20):
    r40 = sprung_mass_on_beam(**YY, n_modes=40)
    a, b = yy20["midspan_displacement"], r40["midspan_displacement"]
    assert np.max(np.abs(a - b)) < 1e-4 * np.max(np.abs(b))
    np.testing.assert_allclose(
        yy20["mass_displacement"],
        r40["mass_displacement"],
        atol=1e-4 * np.max(np.abs(r40["mass_displacement"])),
    )


def test_sprung_mass_soft_spring_is_moving_force():
    """k -> 0: the mass hardly moves and P -> m_v g, i.e. Fryba's moving force.
    With k = 1 N/m the contact-force deviation is ~ k|w| ~ 3e-3 N of 5.6e4 N."""
    L, EI, m = BEAM["length"], BEAM["flexural_rigidity"], BEAM["mass_per_length"]
    mv, v, N = YY["sprung_mass"], YY["speed"], 8
    r = sprung_mass_on_beam(L, EI, m, mv, 1.0, 0.0, v, n_modes=N, n_out=401)
    w_f = fryba_moving_force_displacement(L / 2, r["time"], L, EI, m, v, mv * GRAVITY, n_terms=N)
    assert np.max(np.abs(r["midspan_displacement"] - w_f)) < 1e-6 * np.max(np.abs(w_f))
    np.testing.assert_allclose(r["contact_force"], mv * GRAVITY, rtol=1e-6)


def test_sprung_mass_vehicle_equation_residual(yy20):
    """Check m_v y'' = P - m_v g on the output (finite differences of y_v)."""
    r = yy20
    t, y = r["time"], r["mass_displacement"]
    dt = t[1] - t[0]
    ydd = (y[2:] - 2 * y[1:-1] + y[:-2]) / dt**2
    rhs = (r["contact_force"][1:-1] - YY["sprung_mass"] * GRAVITY) / YY["sprung_mass"]
    assert np.max(np.abs(ydd - rhs)) < 1e-3 * np.max(np.abs(rhs))


def test_sprung_mass_quasi_static_crossing():
    """v = 1 m/s with suspension and beam damping: when the mass is at
    midspan the beam deflection equals the static value of the same 5-mode
    series, -(2 P L^3/(pi^4 EI)) sum_{n odd<=5} 1/n^4, the mass follows the
    beam and P = m_v g (tolerances 5e-4 relative; residual dynamics)."""
    L, EI, m = BEAM["length"], BEAM["flexural_rigidity"], BEAM["mass_per_length"]
    mv, k = YY["sprung_mass"], YY["stiffness"]
    c = 2 * 0.05 * np.sqrt(k * mv)
    r = sprung_mass_on_beam(L, EI, m, mv, k, c, 1.0, n_modes=5, n_out=501, beam_damping_ratio=0.02)
    i = np.argmin(np.abs(r["contact_position"] - L / 2))
    P = mv * GRAVITY
    w_static = -2 * P * L**3 / (np.pi**4 * EI) * (1 + 1 / 3**4 + 1 / 5**4)
    assert r["midspan_displacement"][i] == pytest.approx(w_static, rel=5e-4)
    assert r["mass_displacement"][i] == pytest.approx(r["contact_displacement"][i], rel=5e-4)
    assert r["contact_force"][i] == pytest.approx(P, rel=5e-4)


# ---------------------------------------------------------------------------
# Continuous beam frequencies
# ---------------------------------------------------------------------------
def _fe_frequencies(spans, EI, m, n_freq, n_el=60):
    """Independent check: cubic Hermite beam FE with consistent mass."""
    spans = np.asarray(spans, float)
    EI = np.broadcast_to(EI, spans.shape)
    m = np.broadcast_to(m, spans.shape)
    ne = n_el * spans.size
    ndof = 2 * (ne + 1)
    K = np.zeros((ndof, ndof))
    M = np.zeros((ndof, ndof))
    for s, (Ls, EIs, ms) in enumerate(zip(spans, EI, m)):
        h = Ls / n_el
        ke = (
            EIs
            / h**3
            * np.array(
                [
                    [12, 6 * h, -12, 6 * h],
                    [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                    [-12, -6 * h, 12, -6 * h],
                    [6 * h, 2 * h * h, -6 * h, 4 * h * h],
                ]
            )
        )
        me = (
            ms
            * h
            / 420
            * np.array(
                [
                    [156, 22 * h, 54, -13 * h],
                    [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                    [54, 13 * h, 156, -22 * h],
                    [-13 * h, -3 * h * h, -22 * h, 4 * h * h],
                ]
            )
        )
        for e in range(n_el):
            d = 2 * (s * n_el + e) + np.arange(4)
            K[np.ix_(d, d)] += ke
            M[np.ix_(d, d)] += me
    fixed = [2 * (s * n_el) for s in range(spans.size + 1)]
    free = np.setdiff1d(np.arange(ndof), fixed)
    w2 = eigh(
        K[np.ix_(free, free)], M[np.ix_(free, free)], eigvals_only=True, subset_by_index=[0, n_freq - 1]
    )
    return np.sqrt(w2) / (2 * np.pi)


def test_single_span_frequencies():
    L, EI, m = 30.0, 5e10, 8000.0
    f = continuous_beam_frequencies([L], EI, m, 8)
    n = np.arange(1, 9)
    np.testing.assert_allclose(f, n**2 * np.pi / (2 * L**2) * np.sqrt(EI / m), rtol=1e-12)


def test_two_equal_spans():
    """Antisymmetric modes: simply supported span, lambda = n pi.  Symmetric
    modes: propped cantilever, tan(lambda) = tanh(lambda): 3.9266, 7.0686
    (Blevins 1979, two-span table: 3.142, 3.927, 6.283, 7.069)."""
    L, EI, m = 20.0, 1e10, 5000.0
    f = continuous_beam_frequencies([L, L], EI, m, 6)
    lam = L * (((2 * np.pi * f) ** 2) * m / EI) ** 0.25
    g = lambda x: np.tan(x) - np.tanh(x)  # noqa: E731
    r1 = brentq(g, np.pi + 0.1, 1.5 * np.pi - 1e-9)
    r2 = brentq(g, 2 * np.pi + 0.1, 2.5 * np.pi - 1e-9)
    r3 = brentq(g, 3 * np.pi + 0.1, 3.5 * np.pi - 1e-9)
    np.testing.assert_allclose(lam, [np.pi, r1, 2 * np.pi, r2, 3 * np.pi, r3], rtol=1e-11)
    np.testing.assert_allclose(lam[:4], [3.142, 3.927, 6.283, 7.069], atol=6e-4)
    assert f[1] / f[0] == pytest.approx((3.9266 / np.pi) ** 2, rel=1e-4)  # 1.5622
    assert f[2] / f[0] == pytest.approx(4.0, rel=1e-12)


def test_three_equal_spans_blevins():
    """Three equal spans (4 equally spaced pinned supports), lambda = beta L:
    3.142, 3.556, 4.297, 6.283, 6.708, 7.430 (lambda^2 = 9.870, 12.65, 18.47,
    39.48, 44.99, 55.20), frequency ratios 1, 1.281, 1.871, 4 -- the values of
    Blevins (1979), table for continuous beams on equally spaced supports,
    to the 3-4 digits tabulated there.  (A lambda^2 = 12.68 sometimes quoted
    for mode 2 is off: the exact value is 12.648.)  Confirmed independently by
    a Hermite FE model to 1e-6."""
    L, EI, m = 15.0, 3e9, 4000.0
    f = continuous_beam_frequencies([L] * 3, EI, m, 6)
    lam = L * (((2 * np.pi * f) ** 2) * m / EI) ** 0.25
    np.testing.assert_allclose(lam, [3.142, 3.556, 4.297, 6.283, 6.708, 7.430], atol=6e-4)
    np.testing.assert_allclose(f[:4] / f[0], [1.0, 1.2815, 1.8713, 4.0], atol=1e-4)
    np.testing.assert_allclose(f, _fe_frequencies([L] * 3, EI, m, 6), rtol=1e-6)


def test_unequal_spans_variable_properties_vs_fe():
    spans = [18.0, 25.0, 14.0, 21.0]
    EI = [6e9, 9e9, 5e9, 7e9]
    m = [3000.0, 3500.0, 2800.0, 3100.0]
    f = continuous_beam_frequencies(spans, EI, m, 10)
    np.testing.assert_allclose(f, _fe_frequencies(spans, EI, m, 10), rtol=1e-6)
    assert np.all(np.diff(f) > 0)


def test_many_equal_spans_cluster_multiplicity():
    """N equal spans: the first frequency band holds exactly N frequencies,
    bounded by the pinned-pinned (lambda = pi, itself an eigenvalue) and the
    clamped-clamped (lambda = 4.7300) span frequencies (Miles 1956, "Vibration
    of beams on many supports", J. Eng. Mech. Div. ASCE 82(EM1)); checked
    with 5 spans, also vs FE."""
    L, EI, m = 10.0, 1e9, 1000.0
    f = continuous_beam_frequencies([L] * 5, EI, m, 10)
    lam = L * (((2 * np.pi * f) ** 2) * m / EI) ** 0.25
    assert lam[0] == pytest.approx(np.pi, rel=1e-12)
    assert np.all(lam[:5] < 4.7300) and lam[5] == pytest.approx(2 * np.pi, rel=1e-12)
    np.testing.assert_allclose(f, _fe_frequencies([L] * 5, EI, m, 10, n_el=40), rtol=2e-6)


# ---------------------------------------------------------------------------
# Influence lines
# ---------------------------------------------------------------------------
def test_pycba_sign_conventions():
    """pycba on a simple span, P = 1 kN downward at midspan: M = +P L/4
    (sagging positive) and D = -P L^3/(48 EI) (upward positive)."""
    import pycba  # deferred: pycba imports matplotlib (1.6 s), for this test only

    L, EI, P = 10.0, 2e8, 1000.0
    ba = pycba.BeamAnalysis([L], EI, [-1, 0, -1, 0], [[1, 2, P, L / 2]])
    ba.analyze(npts=1000)
    res = ba.beam_results.at(L / 2)
    assert res["M"] == pytest.approx(P * L / 4, rel=1e-12)
    assert res["D"] == pytest.approx(-P * L**3 / (48 * EI), rel=1e-5)


@pytest.mark.parametrize("response", ["displacement", "bending_moment"])
@pytest.mark.parametrize("station", [0.0, 3.3, 6.25, 12.5, 17.1, 25.0])
def test_influence_line_pycba_vs_closed_form(response, station):
    L, EI = 25.0, 8.323e9
    pos = np.linspace(0.0, L, 41)
    a = influence_line_pycba([L], EI, station, pos, response)
    b = influence_line_closed_form_simply_supported(L, EI, station, pos, response)
    scale = (L**3 / (48 * EI)) if response == "displacement" else L / 4
    assert np.max(np.abs(a - b)) < 1e-6 * scale


def test_closed_form_values_and_reciprocity():
    L, EI = 20.0, 1e9
    w = influence_line_closed_form_simply_supported(L, EI, L / 2, [L / 2], "displacement")
    assert w[0] == pytest.approx(-(L**3) / (48 * EI), rel=1e-14)
    M = influence_line_closed_form_simply_supported(L, EI, L / 2, [L / 2], "bending_moment")
    assert M[0] == pytest.approx(L / 4, rel=1e-14)
    x = np.linspace(0, L, 17)
    G = np.array([influence_line_closed_form_simply_supported(L, EI, s, x, "displacement") for s in x])
    np.testing.assert_allclose(G, G.T, atol=1e-16)  # Maxwell-Betti


def test_influence_line_two_span_three_moment():
    """Two equal spans: interior-support moment for a unit load at a in span 1
    (three-moment equation): M_B = -a (L^2 - a^2)/(4 L^2); symmetric for span 2.
    Displacement influence lines satisfy Maxwell-Betti reciprocity."""
    L, EI = 12.0, 5e8
    pos = np.linspace(0, 2 * L, 49)
    MB = influence_line_pycba([L, L], EI, L, pos, "bending_moment")
    a = np.where(pos <= L, pos, 2 * L - pos)
    np.testing.assert_allclose(MB, -a * (L**2 - a**2) / (4 * L**2), atol=1e-12)
    s1, s2 = 5.0, 19.0
    d12 = influence_line_pycba([L, L], EI, s1, [s2], "displacement")[0]
    d21 = influence_line_pycba([L, L], [EI, EI], s2, [s1], "displacement")[0]
    assert d12 == pytest.approx(d21, rel=1e-6)
    assert d12 > 0  # load in span 2 lifts span 1
