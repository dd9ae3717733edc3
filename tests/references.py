"""Independent reference solutions for the ``bridgevbi`` test suite.

Everything in this module is written from textbook equations in plain
numpy/scipy (plus ``pycba`` for the static influence lines).  Nothing is
imported from ``bridgevbi``: these functions are the *independent* references
that the package's results are compared with.

Conventions (all functions)
---------------------------
* SI units throughout: [m], [s], [kg], [N], [Pa], [N m^2].
* Vertical displacement is positive **upward**; a downward load therefore
  gives a negative deflection.
* Bending moment is positive when **sagging** (tension at the bottom fibre).
* Loads are given as positive numbers meaning a **downward** force [N].
* ``x`` is measured from the left-hand support [m]; a moving load enters at
  ``x = 0`` at ``t = 0`` and travels in the +x direction.

Sources
-------
[F72]  L. Fryba, *Vibration of Solids and Structures under Moving Loads*,
       Noordhoff, 1972 (3rd ed. Thomas Telford, 1999), ch. 1.
[YY97] Y.-B. Yang, J.-D. Yau, "Vehicle-bridge interaction element for dynamic
       analysis", J. Struct. Eng. ASCE 123(11), 1512-1518, 1997.
[YYW04] Y.-B. Yang, J.-D. Yau, Y.-S. Wu, *Vehicle-Bridge Interaction
       Dynamics*, World Scientific, 2004, ch. 2.
[C75]  R.W. Clough, J. Penzien, *Dynamics of Structures*, McGraw-Hill, 1975
       (damped SDOF response to harmonic loading; dynamic stiffness of a
       beam element, ch. 19/20).
[WW71] W.H. Wittrick, F.W. Williams, "A general algorithm for computing
       natural frequencies of elastic structures", Q. J. Mech. Appl. Math.
       24(3), 263-284, 1971;  F.W. Williams, W.H. Wittrick, "An automatic
       computational procedure for calculating natural frequencies of skeletal
       structures", Int. J. Mech. Sci. 12, 781-791, 1970.
[B79]  R.D. Blevins, *Formulas for Natural Frequency and Mode Shape*,
       Van Nostrand Reinhold, 1979, table 8-1 (single-span beams) and the table of
       continuous beams on equally spaced pinned supports.
[R02]  W.C. Young, R.G. Budynas, *Roark's Formulas for Stress and Strain*,
       7th ed., McGraw-Hill, 2002, table 8.1 case 1e (simply supported beam,
       concentrated load).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

__all__ = [
    "GRAVITY",
    "continuous_beam_frequencies",
    "fryba_moving_force_displacement",
    "fryba_speed_parameter",
    "influence_line_closed_form_simply_supported",
    "influence_line_pycba",
    "simply_supported_frequencies",
    "sprung_mass_on_beam",
    "static_midspan_deflection_point_load",
]

#: Gravitational acceleration used by the sprung-mass reference [m/s^2].
GRAVITY = 9.81


# ---------------------------------------------------------------------------
# Simply supported beam: modal data
# ---------------------------------------------------------------------------
def simply_supported_frequencies(length, flexural_rigidity, mass_per_length, n):
    r"""Circular natural frequencies of a simply supported Euler-Bernoulli beam.

    .. math::  \omega_n = \left(\frac{n\pi}{L}\right)^2 \sqrt{EI/m}

    Source: [F72] ch. 1 (§1.1-1.2); [B79] table 8-1 (pinned-pinned).

    Parameters
    ----------
    length : float
        Span ``L`` [m].
    flexural_rigidity : float
        ``EI`` [N m^2].
    mass_per_length : float
        ``m`` [kg/m].
    n : int or array_like of int
        Mode number(s), 1-based [-].

    Returns
    -------
    numpy.ndarray or float
        ``omega_n`` [rad/s].
    """
    n = np.asarray(n, dtype=float)
    return (n * np.pi / length) ** 2 * np.sqrt(flexural_rigidity / mass_per_length)


def fryba_speed_parameter(length, flexural_rigidity, mass_per_length, speed):
    r"""Fryba's dimensionless speed parameter :math:`\alpha`.

    .. math::  \alpha = \frac{v}{2 f_1 L} = \frac{\pi v}{\omega_1 L},
               \qquad \omega_1 = \frac{\pi^2}{L^2}\sqrt{EI/m}

    Source: [F72] ch. 1 (§1.2, definition of the speed parameter).  :math:`\alpha = 1` is the "critical speed"
    ``v_cr = 2 f_1 L`` at which the forcing frequency of mode 1,
    :math:`\pi v / L`, equals :math:`\omega_1`.

    Parameters
    ----------
    length : float
        Span ``L`` [m].
    flexural_rigidity : float
        ``EI`` [N m^2].
    mass_per_length : float
        ``m`` [kg/m].
    speed : float
        Load speed ``v`` [m/s].

    Returns
    -------
    float
        ``alpha`` [-].
    """
    omega1 = simply_supported_frequencies(length, flexural_rigidity, mass_per_length, 1)
    return float(np.pi * speed / (omega1 * length))


def static_midspan_deflection_point_load(length, flexural_rigidity, load=1.0):
    r"""Static mid-span deflection *magnitude* under a mid-span point load.

    .. math::  w_0 = \frac{P L^3}{48 EI}

    Source: [R02] table 8.1 case 1e with ``a = L/2``; [F72] ch. 1 (§1.2).
    This is the normalising deflection of Fryba's dynamic coefficient.
    Returned as a positive magnitude; in this module's sign convention the
    actual static deflection is ``-w_0``.

    Parameters
    ----------
    length : float
        Span ``L`` [m].
    flexural_rigidity : float
        ``EI`` [N m^2].
    load : float, optional
        ``P`` [N] (downward positive). Default 1 N.

    Returns
    -------
    float
        ``w_0`` [m] (positive number).
    """
    return load * length**3 / (48.0 * flexural_rigidity)


# ---------------------------------------------------------------------------
# 1. Fryba: constant force moving over a simply supported beam
# ---------------------------------------------------------------------------
def _sdof_harmonic_zero_ic(t, omega, Omega, zeta):
    r"""Response of :math:`\ddot q + 2\zeta\omega\dot q + \omega^2 q = \sin\Omega t`.

    Zero initial conditions, unit force amplitude per unit mass.  Broadcasting
    over ``t``, ``omega``, ``Omega`` (``zeta`` scalar).  Returns ``(q, qdot)``.

    * ``zeta == 0``: the classic undamped solution ([C75] ch. 3, undamped harmonic loading),
      :math:`q = (\sin\Omega t - r\sin\omega t)/(\omega^2-\Omega^2)`, is
      rewritten with ``delta = Omega - omega`` as

      .. math::
         q = -\frac{2\cos(\tfrac{\Omega+\omega}{2}t)}{\omega+\Omega}\,
              \frac{\sin(\delta t/2)}{\delta}
              + \frac{\sin\omega t}{\omega(\omega+\Omega)},\qquad
         \dot q = \frac{2\Omega\sin(\tfrac{\Omega+\omega}{2}t)}{\omega+\Omega}
              \,\frac{\sin(\delta t/2)}{\delta}

      with :math:`\sin(\delta t/2)/\delta = (t/2)\,\mathrm{sinc}(\delta t/2\pi)`.
      This is algebraically identical, free of the 0/0 at resonance and
      reduces exactly to :math:`q = (\sin\omega t - \omega t\cos\omega t)/(2\omega^2)`
      for ``Omega == omega`` -- no perturbation needed.
    * ``0 < zeta < 1``: Duhamel integral with the impulse response
      :math:`h(t) = (e^{st} - e^{\bar s t})/(s-\bar s)`,
      :math:`s = -\zeta\omega + i\omega_d`, :math:`\omega_d = \omega\sqrt{1-\zeta^2}`,
      applied to the complex forcing :math:`e^{i\Omega t}` (``q = Im z``):

      .. math::
         z(t) = \frac{e^{st}E(i\Omega-s,t) - e^{\bar s t}E(i\Omega-\bar s,t)}{s-\bar s},
         \qquad
         \dot z(t) = \frac{s\,e^{st}E(i\Omega-s,t) - \bar s\,e^{\bar s t}E(i\Omega-\bar s,t)}{s-\bar s},

      with :math:`E(a,t) = \int_0^t e^{a\tau}d\tau = (e^{at}-1)/a`; the products
      :math:`e^{st}E(i\Omega-s,t)` are evaluated by a complex ``expm1`` when
      :math:`|at|\le 1` (``E -> t`` as ``a -> 0``) and as
      :math:`(e^{i\Omega t}-e^{st})/a` otherwise (no overflow).  This equals the usual
      particular + homogeneous solution ([C75] ch. 3, damped harmonic
      loading) but stays
      accurate for any ``zeta`` including the near-resonant, lightly damped
      case where the textbook form suffers cancellation.
    """
    if zeta == 0.0:
        s = omega + Omega
        delta = Omega - omega
        half = 0.5 * t * np.sinc(delta * t / (2.0 * np.pi))  # sin(delta t/2)/delta
        q = -2.0 * np.cos(0.5 * s * t) * half / s + np.sin(omega * t) / (omega * s)
        qd = 2.0 * Omega * np.sin(0.5 * s * t) * half / s
        return q, qd
    wd = omega * np.sqrt(1.0 - zeta**2)
    s1 = -zeta * omega + 1j * wd
    s2 = np.conj(s1)
    G1 = _exp_st_times_E(s1, 1j * Omega - s1, t)
    G2 = _exp_st_times_E(s2, 1j * Omega - s2, t)
    den = s1 - s2
    z = (G1 - G2) / den
    zd = (s1 * G1 - s2 * G2) / den
    return z.imag, zd.imag


def _exp_st_times_E(s, a, t):
    """``exp(s t) * (exp(a t) - 1) / a`` for complex ``s``, ``a`` (``a + s = i Omega``).

    For ``|a t| <= 1`` a cancellation-free complex ``expm1`` is used
    (-> ``t exp(s t)`` as ``a -> 0``); otherwise the equivalent
    ``(exp((s + a) t) - exp(s t)) / a``, which cannot overflow for
    ``Re(s) <= 0`` and ``Re(s + a) = 0``.
    """
    s, a, t = np.broadcast_arrays(
        np.asarray(s, dtype=complex), np.asarray(a, dtype=complex), np.asarray(t, dtype=float)
    )
    at = a * t
    near = np.abs(at) <= 1.0
    zr, zi = np.where(near, at.real, 0.0), np.where(near, at.imag, 0.0)
    em1 = (np.expm1(zr) * np.cos(zi) - 2.0 * np.sin(0.5 * zi) ** 2) + 1j * np.exp(zr) * np.sin(zi)
    a_safe = np.where(a == 0.0, 1.0, a)
    e_st = np.exp(s * t)
    g_near = np.where(a == 0.0, t * e_st, e_st * em1 / a_safe)
    g_far = (np.exp((s + a) * t) - e_st) / a_safe
    return np.where(near, g_near, g_far)


def _sdof_free(tau, q0, qd0, omega, zeta):
    r"""Free vibration of a (damped) SDOF from ``(q0, qd0)`` after a time ``tau``.

    .. math::
       q(\tau) = e^{-\zeta\omega\tau}\left[q_0\cos\omega_d\tau +
       \frac{\dot q_0 + \zeta\omega q_0}{\omega_d}\sin\omega_d\tau\right]

    Source: [C75] ch. 2 (damped free vibration).
    """
    wd = omega * np.sqrt(1.0 - zeta**2)
    return np.exp(-zeta * omega * tau) * (
        q0 * np.cos(wd * tau) + (qd0 + zeta * omega * q0) / wd * np.sin(wd * tau)
    )


def fryba_moving_force_displacement(
    x,
    t,
    length,
    flexural_rigidity,
    mass_per_length,
    speed,
    load,
    n_terms=200,
    damping_ratio=0.0,
    response="displacement",
):
    r"""Displacement of a simply supported beam under a moving constant force.

    A constant downward force ``P = load`` enters the simply supported
    Euler-Bernoulli beam at ``x = 0`` at ``t = 0`` and moves at constant speed
    ``v``.  The beam is initially at rest and undeformed.  Modal expansion
    with the (non-normalised) modes :math:`\sin(n\pi x/L)` [F72 §1.2]:

    .. math::
       w(x,t) = \sum_{n=1}^{N} q_n(t)\,\sin\frac{n\pi x}{L},\qquad
       \ddot q_n + 2\zeta\omega_n\dot q_n + \omega_n^2 q_n
           = -\frac{2P}{mL}\sin\Omega_n t\quad (0\le t\le L/v),

    with :math:`\omega_n = (n\pi/L)^2\sqrt{EI/m}`,
    :math:`\Omega_n = n\pi v/L` (the minus sign because ``w`` is upward and
    the force downward; ``2/(mL)`` is the inverse modal mass
    :math:`(\int_0^L m\sin^2)^{-1}`).  Each modal equation is solved in closed
    form with zero initial conditions (see :func:`_sdof_harmonic_zero_ic`).
    For ``zeta = 0`` this is Fryba's undamped series ([F72] §1.3.2):

    .. math::
       w(x,t) = -\frac{2PL^3}{\pi^4 EI}\sum_n \frac{1}{n^2(n^2-\alpha^2)}
       \left[\sin n\omega t - \frac{\alpha}{n}\sin\omega_n t\right]
       \sin\frac{n\pi x}{L},\qquad \omega = \pi v/L,\ \alpha = \pi v/(\omega_1 L).

    The resonance ``alpha = n`` (``Omega_n = omega_n``) is handled *exactly*
    by an algebraically equivalent form of the undamped solution that has no
    0/0 (the limit is :math:`(\sin\omega_n t-\omega_n t\cos\omega_n t)/(2\omega_n^2)`),
    so no perturbation is used.  For ``t > L/v`` (force has left) each mode
    vibrates freely from its state at ``t = L/v`` ([C75] ch. 2).  For
    ``t < 0`` the displacement is zero.

    Damping: the same modal damping ratio ``zeta`` is applied to every mode
    (Fryba ch. 1 instead uses a mass-proportional damping with a single
    circular frequency of damping :math:`\omega_b`, i.e.
    :math:`\zeta_n = \omega_b/\omega_n`; the two agree for mode 1).

    Parameters
    ----------
    x : float or array_like
        Position(s) along the beam [m], ``0 <= x <= L``.
    t : array_like
        Times [s] (any order; may extend beyond ``L/v``).
    length : float
        Span ``L`` [m].
    flexural_rigidity : float
        ``EI`` [N m^2].
    mass_per_length : float
        ``m`` [kg/m].
    speed : float
        ``v`` [m/s], > 0.
    load : float
        ``P`` [N], positive = downward.
    n_terms : int, optional
        Number of modes ``N`` in the series [-]. Default 200.  The deflection
        series converges like :math:`n^{-4}`.
    damping_ratio : float, optional
        Modal damping ratio ``zeta`` [-], ``0 <= zeta < 1``. Default 0.
    response : {"displacement", "bending_moment"}
        ``"bending_moment"`` returns M = EI w'' = -EI Σ (nπ/L)² q_n sin(nπx/L)
        [N m], sagging positive; that series converges only like 1/N (use
        thousands of terms).

    Returns
    -------
    numpy.ndarray
        Displacement [m], upward positive (or moment [N m]), shape ``t.shape``
        for scalar ``x`` or ``x.shape + t.shape`` for array ``x``.
    """
    zeta = float(damping_ratio)
    if not 0.0 <= zeta < 1.0:
        raise ValueError("damping_ratio must satisfy 0 <= zeta < 1")
    if speed <= 0:
        raise ValueError("speed must be > 0")
    L, EI, m, v, P = map(float, (length, flexural_rigidity, mass_per_length, speed, load))
    x_arr = np.asarray(x, dtype=float)
    t_arr = np.asarray(t, dtype=float)
    tt = t_arr.ravel()[None, :]  # (1, Nt)
    n = np.arange(1, int(n_terms) + 1, dtype=float)[:, None]  # (N, 1)
    omega = (n * np.pi / L) ** 2 * np.sqrt(EI / m)
    Omega = n * np.pi * v / L
    F = -2.0 * P / (m * L)  # modal force amplitude per unit modal mass [m/s^2]
    T = L / v

    qT, qdT = _sdof_harmonic_zero_ic(np.array([[T]]), omega, Omega, zeta)
    phi = np.sin(np.pi * np.outer(x_arr.ravel(), n.ravel()) / L)  # (Nx, N)
    if response == "bending_moment":
        phi = -EI * (n.ravel() * np.pi / L) ** 2 * phi
    elif response != "displacement":
        raise ValueError("response must be 'displacement' or 'bending_moment'")
    w = np.empty((phi.shape[0], tt.shape[1]))
    chunk = max(1, 200_000 // n.shape[0])  # bound the (N, chunk) work arrays
    for i0 in range(0, tt.shape[1], chunk):
        tc = tt[:, i0 : i0 + chunk]
        q_on, _ = _sdof_harmonic_zero_ic(np.clip(tc, 0.0, T), omega, Omega, zeta)
        q_off = _sdof_free(np.maximum(tc - T, 0.0), qT, qdT, omega, zeta)
        q = F * np.where(tc <= T, q_on, q_off)
        q = np.where(tc < 0.0, 0.0, q)  # (N, chunk)
        w[:, i0 : i0 + chunk] = phi @ q
    return w.reshape(x_arr.shape + t_arr.shape)


# ---------------------------------------------------------------------------
# 2. Sprung mass (1-DOF vehicle) on a simply supported beam
# ---------------------------------------------------------------------------
def sprung_mass_on_beam(
    length,
    flexural_rigidity,
    mass_per_length,
    sprung_mass,
    stiffness,
    damping,
    speed,
    n_modes=20,
    t_end=None,
    rtol=1e-10,
    atol=1e-13,
    n_out=2001,
    *,
    beam_damping_ratio=0.0,
    gravity=GRAVITY,
):
    r"""Sprung mass crossing a simply supported beam (coupled modal solution).

    Model of [YY97] and [YYW04] ch. 2: a mass ``m_v`` on a spring ``k`` and
    dashpot ``c`` whose (massless) lower end stays in contact with the beam
    at ``x_c = v t``.  Gravity ``m_v g`` acts on the mass.  Beam modes
    :math:`\phi_n(x) = \sin(n\pi x/L)` (non-normalised).

    Unknowns: beam modal coordinates ``q_n`` (upward displacement
    :math:`w = \sum\phi_n q_n`) and the mass displacement ``y_v`` measured
    upward from its static-equilibrium position (spring pre-compressed by
    ``m_v g / k``).  Contact-point kinematics

    .. math::
       w_c = \sum_n \phi_n(vt)\,q_n,\qquad
       \dot w_c = \sum_n\left[\phi_n(vt)\,\dot q_n + v\,\phi_n'(vt)\,q_n\right].

    Contact force (compression positive, including the static weight)

    .. math::  P(t) = m_v g - k(y_v - w_c) - c(\dot y_v - \dot w_c).

    Equations of motion

    .. math::
       m_v\ddot y_v + c(\dot y_v - \dot w_c) + k(y_v - w_c) = 0,

       \ddot q_n + 2\zeta_b\omega_n\dot q_n + \omega_n^2 q_n
           = -\frac{2}{mL}\,\phi_n(vt)\,P(t),

    with :math:`\omega_n = (n\pi/L)^2\sqrt{EI/m}`.  Because the wheel is
    massless, ``P`` depends on ``q, q_dot, y_v, y_v_dot`` only, so the system
    is an explicit first-order ODE of size ``2 n_modes + 2``.

    Initial state: beam at rest and undeformed, mass at rest at its static
    equilibrium (``y_v = y_v_dot = 0``) at ``x = 0`` (where ``phi_n = 0``, so
    there is no initial jump).  Integrated with
    ``scipy.integrate.solve_ivp(method="DOP853")`` only while the mass is on
    the beam, ``0 <= t <= t_end <= L/v``; results are returned on a uniform
    grid of ``n_out`` points (dense output of the integrator).

    Parameters
    ----------
    length : float
        Span ``L`` [m].
    flexural_rigidity : float
        ``EI`` [N m^2].
    mass_per_length : float
        ``m`` [kg/m].
    sprung_mass : float
        ``m_v`` [kg].
    stiffness : float
        Suspension stiffness ``k`` [N/m].
    damping : float
        Suspension damping ``c`` [N s/m].
    speed : float
        ``v`` [m/s], > 0.
    n_modes : int, optional
        Number of beam modes [-]. Default 20.
    t_end : float, optional
        End time [s], ``<= L/v``. Default ``L/v`` (mass reaches ``x = L``).
    rtol, atol : float, optional
        Tolerances passed to ``solve_ivp`` [-] / [m, m/s].
    n_out : int, optional
        Number of output time points [-]. Default 2001.
    beam_damping_ratio : float, optional (keyword only)
        Modal damping ratio ``zeta_b`` of every beam mode [-]. Default 0.
    gravity : float, optional (keyword only)
        ``g`` [m/s^2]. Default 9.81.

    Returns
    -------
    dict
        ``time`` [s]; ``midspan_displacement`` [m] (upward positive);
        ``mass_displacement`` [m] (``y_v``, upward from static equilibrium);
        ``contact_force`` [N] (compression positive, includes ``m_v g``);
        ``contact_position`` [m]; ``contact_displacement`` [m] (``w_c``);
        ``modal_coordinates`` [m], shape ``(n_modes, n_out)``;
        ``beam_frequencies_hz`` [Hz]; ``vehicle_frequency_hz`` [Hz]
        (:math:`\sqrt{k/m_v}/2\pi`); ``solver`` (the ``OdeResult``).
    """
    L, EI, m = float(length), float(flexural_rigidity), float(mass_per_length)
    mv, k, c, v, g = float(sprung_mass), float(stiffness), float(damping), float(speed), float(gravity)
    if v <= 0:
        raise ValueError("speed must be > 0")
    T = L / v
    if t_end is None:
        t_end = T
    if t_end > T * (1 + 1e-12):
        raise ValueError("t_end must not exceed L/v (mass leaves the beam)")
    N = int(n_modes)
    n = np.arange(1, N + 1, dtype=float)
    kn = n * np.pi / L
    omega = kn**2 * np.sqrt(EI / m)
    zb = float(beam_damping_ratio)
    gen = 2.0 / (m * L)  # inverse modal mass [1/kg]

    w2 = omega**2
    cq = 2.0 * zb * omega  # modal damping coefficients [1/s]
    kv = kn * v
    mvg = mv * g

    def contact(tt, y):
        """phi_n(vt), w_c, P(t) for state y (P: compression positive, incl. m_v g)."""
        th = kn * (v * tt)
        phi = np.sin(th)
        q, qd = y[:N], y[N : 2 * N]
        wc = phi @ q
        wcd = phi @ qd + (kv * np.cos(th)) @ q
        P = mvg - k * (y[2 * N] - wc) - c * (y[2 * N + 1] - wcd)
        return phi, wc, P

    def rhs(tt, y):
        phi, _, P = contact(tt, y)
        out = np.empty_like(y)
        out[:N] = y[N : 2 * N]
        out[N : 2 * N] = -(w2 * y[:N] + cq * y[N : 2 * N] + (gen * P) * phi)
        out[2 * N] = y[2 * N + 1]
        # m_v y_v'' = -k(y_v - w_c) - c(y_v' - w_c') = P - m_v g
        out[2 * N + 1] = (P - mvg) / mv
        return out

    y0 = np.zeros(2 * N + 2)
    t_out = np.linspace(0.0, t_end, int(n_out))
    sol = solve_ivp(rhs, (0.0, t_end), y0, method="DOP853", t_eval=t_out, rtol=rtol, atol=atol)
    if not sol.success:  # pragma: no cover
        raise RuntimeError(sol.message)
    Y = sol.y
    q = Y[:N]
    mid = np.sin(kn * L / 2.0) @ q
    P = np.empty(t_out.size)
    wc = np.empty(t_out.size)
    for i, ti in enumerate(t_out):
        _, wc[i], P[i] = contact(ti, Y[:, i])
    return {
        "time": t_out,
        "midspan_displacement": mid,
        "mass_displacement": Y[2 * N],
        "contact_force": P,
        "contact_position": v * t_out,
        "contact_displacement": wc,
        "modal_coordinates": q,
        "beam_frequencies_hz": omega / (2 * np.pi),
        "vehicle_frequency_hz": np.sqrt(k / mv) / (2 * np.pi),
        "solver": sol,
    }


# ---------------------------------------------------------------------------
# 3. Continuous beam natural frequencies (exact, Wittrick-Williams)
# ---------------------------------------------------------------------------
def _span_rotational_dynamic_stiffness(lam):
    r"""Non-dimensional rotational dynamic stiffness of a span with fixed ends.

    For a uniform Euler-Bernoulli span whose end *translations* are zero and
    whose end rotations are :math:`\theta_a, \theta_b` (same sense), the
    exact harmonic end moments are :math:`M = (EI/L)\,[[s, c],[c, s]]\,\theta`
    with :math:`\lambda = \beta L`, :math:`\beta^4 = \omega^2 m/EI`
    (Kolousek's dynamic stiffness functions; [WW71]; [C75] on the
    exact dynamic stiffness of a beam element):

    .. math::
       s = \lambda\,\frac{\sin\lambda\cosh\lambda - \cos\lambda\sinh\lambda}
                    {1-\cos\lambda\cosh\lambda},\qquad
       c = \lambda\,\frac{\sinh\lambda - \sin\lambda}{1-\cos\lambda\cosh\lambda}.

    Evaluated in the overflow-free form obtained by dividing by
    :math:`\cosh\lambda`; for :math:`\lambda < 0.05` the series
    :math:`s \approx 4 - 4\lambda^4/420`, :math:`c \approx 2 + 3\lambda^4/420`
    (static stiffness minus the consistent rotational mass) avoids
    cancellation.  Static limit: ``s = 4``, ``c = 2``.  Poles at
    :math:`\cos\lambda\cosh\lambda = 1` (clamped-clamped span frequencies).
    """
    lam = np.asarray(lam, dtype=float)
    small = lam < 0.05
    lb = np.where(small, 1.0, lam)
    sech = 1.0 / np.cosh(np.minimum(lb, 700.0))
    tanh = np.tanh(lb)
    den = sech - np.cos(lb)
    s = lb * (np.sin(lb) - np.cos(lb) * tanh) / den
    c = lb * (tanh - np.sin(lb) * sech) / den
    l4 = lam**4
    s = np.where(small, 4.0 - 4.0 * l4 / 420.0, s)
    c = np.where(small, 2.0 + 3.0 * l4 / 420.0, c)
    return s, c


def _clamped_clamped_count(lam):
    r"""Number of clamped-clamped natural frequencies of a span below ``lam``.

    .. math::
       J_0 = i - \tfrac12\left[1 - (-1)^i\,\mathrm{sgn}(1-\cos\lambda\cosh\lambda)\right],
       \qquad i = \lfloor\lambda/\pi\rfloor

    Source: [WW71] (Williams & Wittrick 1970, J0 of a uniform member with
    both ends clamped).  ``sgn(1 - cos cosh)`` is evaluated as
    ``sgn(2 e^{-lam} - cos(lam)(1 + e^{-2 lam}))`` to avoid overflow.
    """
    lam = np.asarray(lam, dtype=float)
    i = np.floor(lam / np.pi)
    sg = np.sign(2.0 * np.exp(-lam) - np.cos(lam) * (1.0 + np.exp(-2.0 * lam)))
    return i - 0.5 * (1.0 - (-1.0) ** i * sg)


def _ww_count(omega, L, EI, m):
    """Wittrick-Williams count J(omega) of natural frequencies below omega."""
    lam = L * (omega**2 * m / EI) ** 0.25
    s, c = _span_rotational_dynamic_stiffness(lam)
    kf = EI / L
    nn = L.size + 1
    K = np.zeros((nn, nn))
    idx = np.arange(L.size)
    K[idx, idx] += kf * s
    K[idx + 1, idx + 1] += kf * s
    K[idx, idx + 1] = kf * c
    K[idx + 1, idx] = kf * c
    # scale symmetrically to unit diagonal magnitude (congruence: keeps inertia)
    d = 1.0 / np.sqrt(np.abs(np.diag(K)) + 1e-300)
    Ks = K * d[:, None] * d[None, :]
    s_neg = int(np.sum(np.linalg.eigvalsh(Ks) < 0.0))
    J0 = int(np.sum(_clamped_clamped_count(lam)))
    return J0 + s_neg


def continuous_beam_frequencies(spans, flexural_rigidity, mass_per_length, n_freq):
    r"""Lowest natural frequencies of a multi-span continuous beam (exact).

    Euler-Bernoulli beam over ``len(spans)`` spans, simply supported at both
    ends and pinned at every intermediate support (zero vertical
    displacement, rotation free and continuous, moment continuous).  ``EI``
    and ``m`` may vary from span to span (constant within a span).

    Method: exact dynamic-stiffness (slope-deflection) formulation with the
    support rotations as unknowns.  Span ``i`` contributes
    :math:`(EI_i/L_i)\,[[s(\lambda_i), c(\lambda_i)],[c, s]]`, with
    :math:`\lambda_i = L_i(\omega^2 m_i/EI_i)^{1/4}` (see
    :func:`_span_rotational_dynamic_stiffness`); the assembled tridiagonal
    matrix ``K(omega)`` is singular at a natural frequency.  Because ``K`` has
    poles at the clamped-clamped frequencies of the spans and its
    determinant does not change sign at every root (e.g. repeated or
    pole-coincident roots), roots are *not* found from det K.  Instead the
    Wittrick-Williams algorithm [WW71] counts the natural frequencies below a
    trial ``omega``:

    .. math::  J(\omega) = \sum_i J_{0,i}(\omega) + s\{K(\omega)\},

    where :math:`s\{K\}` is the number of negative eigenvalues of ``K`` and
    :math:`J_{0,i}` the number of clamped-clamped frequencies of span ``i``
    below ``omega`` (:func:`_clamped_clamped_count`).  The ``r``-th frequency
    is bracketed and located by bisection on ``J(omega) >= r`` to a relative
    tolerance of ~1e-14.  This is robust for equal spans, whose
    pinned-pinned span frequencies are (multiple) eigenvalues of the whole
    beam.

    Checks (tests): one span :math:`f_n = \frac{n^2\pi}{2L^2}\sqrt{EI/m}`;
    two equal spans :math:`\lambda = \pi, 3.9266, 2\pi, 7.0686` (antisymmetric
    modes = simply supported span, symmetric modes = propped cantilever,
    :math:`\tan\lambda = \tanh\lambda`); three equal spans
    :math:`\lambda^2 = 9.870, 12.65, 18.47, 39.48, \ldots` ([B79] table for
    continuous beams on equally spaced supports).

    Parameters
    ----------
    spans : array_like of float
        Span lengths ``L_i`` [m].
    flexural_rigidity : float or array_like
        ``EI`` [N m^2], scalar or one per span.
    mass_per_length : float or array_like
        ``m`` [kg/m], scalar or one per span.
    n_freq : int
        Number of frequencies to return [-].

    Returns
    -------
    numpy.ndarray
        The ``n_freq`` lowest natural frequencies, ascending [Hz]; multiple
        eigenvalues are repeated according to multiplicity.
    """
    L = np.atleast_1d(np.asarray(spans, dtype=float))
    EI = np.broadcast_to(np.asarray(flexural_rigidity, dtype=float), L.shape).astype(float)
    m = np.broadcast_to(np.asarray(mass_per_length, dtype=float), L.shape).astype(float)
    n_freq = int(n_freq)
    if np.any(L <= 0) or np.any(EI <= 0) or np.any(m <= 0):
        raise ValueError("spans, EI and m must be positive")

    def J(w):
        return _ww_count(w, L, EI, m)

    w_scale = np.min((np.pi / L) ** 2 * np.sqrt(EI / m))
    out = np.empty(n_freq)
    w_lo = 0.0  # invariant: J(w_lo) < r
    for r in range(1, n_freq + 1):
        w_hi = max(w_lo, 0.5 * w_scale)
        while J(w_hi) < r:  # expand the bracket upward
            w_lo = w_hi
            w_hi *= 1.25
        a, b = w_lo, w_hi  # J(a) < r <= J(b)
        while b - a > 1e-14 * b:
            mid = 0.5 * (a + b)
            if J(mid) >= r:
                b = mid
            else:
                a = mid
        out[r - 1] = 0.5 * (a + b)
        w_lo = a  # J(a) < r < r + 1: valid lower bound for the next root
    return out / (2.0 * np.pi)


# ---------------------------------------------------------------------------
# 4. Static influence lines
# ---------------------------------------------------------------------------
def _locate(spans, pos):
    """Return (1-based span index, local coordinate) of global position ``pos``."""
    edges = np.concatenate([[0.0], np.cumsum(spans)])
    total = edges[-1]
    tol = 1e-12 * total
    if pos < -tol or pos > total + tol:
        raise ValueError(f"position {pos} outside the beam [0, {total}]")
    pos = min(max(pos, 0.0), total)
    i = int(np.searchsorted(edges, pos, side="right")) - 1
    i = min(max(i, 0), len(spans) - 1)
    return i + 1, pos - edges[i]


def influence_line_pycba(spans, flexural_rigidity, station, positions, response, npts=4000):
    r"""Static influence line of a continuous beam computed with ``pycba``.

    Response at the fixed section ``x = station`` due to a unit downward force
    (1 N) placed in turn at each ``x`` in ``positions``.  The beam is simply
    supported at both ends and pinned at intermediate supports (pycba
    restraint vector ``[-1, 0]`` per node).  One ``pycba.BeamAnalysis`` per
    load position, point load ``[span, 2, 1.0, a]``; the response is read by
    linear interpolation of pycba's member results (``npts`` stations per
    span; pycba integrates the curvature twice by the trapezoidal rule, so its
    displacement carries a relative error of order ``(1/npts)^2`` -- about
    1e-4 at pycba's default ``npts = 100`` and ~6e-8 at the default used
    here; the bending moment is exact to round-off).

    pycba sign conventions (checked in the tests on a simple span, ``P L/4``
    and ``P L^3/(48 EI)``): loads positive downward, deflection ``D`` positive
    upward, member bending moment ``M`` positive sagging -- i.e. identical to
    this module's convention, so no conversion is applied.

    Parameters
    ----------
    spans : array_like of float
        Span lengths [m].
    flexural_rigidity : float or array_like
        ``EI`` [N m^2], scalar or one per span.
    station : float
        Section where the response is evaluated, from the left end [m].
    positions : array_like of float
        Load positions from the left end [m].
    response : {"displacement", "bending_moment"}
        ``"displacement"`` [m/N] upward positive (negative under the load);
        ``"bending_moment"`` [N m/N] sagging positive.
    npts : int, optional
        pycba evaluation points per span [-]. Default 4000.

    Returns
    -------
    numpy.ndarray
        Influence ordinates, shape of ``positions``: [m/N] or [N m/N].
    """
    import pycba  # deferred: pycba imports matplotlib (1.6 s), needed only for influence lines

    key = {"displacement": "D", "bending_moment": "M"}.get(response)
    if key is None:
        raise ValueError("response must be 'displacement' or 'bending_moment'")
    spans = np.atleast_1d(np.asarray(spans, dtype=float))
    EI = flexural_rigidity
    if np.ndim(EI) > 0:
        EI = list(np.asarray(EI, dtype=float))
    R = [-1, 0] * (len(spans) + 1)
    pos = np.asarray(positions, dtype=float)
    out = np.empty(pos.size)
    _locate(spans, float(station))  # validates station
    for j, p in enumerate(pos.ravel()):
        i_span, a = _locate(spans, float(p))
        ba = pycba.BeamAnalysis(list(spans), EI, R, [[i_span, 2, 1.0, a]])
        ba.analyze(npts=npts)
        out[j] = ba.beam_results.at(float(station), attrs=(key,))[key]
    return out.reshape(pos.shape)


def influence_line_closed_form_simply_supported(length, flexural_rigidity, station, positions, response):
    r"""Closed-form static influence line of a simply supported beam.

    Unit downward force at ``a`` (``b = L - a``), section at ``x``.
    Bending moment, sagging positive ([R02] table 8.1 case 1e):

    .. math::
       M(x) = \frac{b\,x}{L}\ (x \le a), \qquad M(x) = \frac{a\,(L-x)}{L}\ (x \ge a).

    Displacement, upward positive (so negative):

    .. math::
       w(x) = -\frac{b\,x\,(L^2-b^2-x^2)}{6 L EI}\ (x\le a),\qquad
       w(x) = -\frac{a\,(L-x)\,(L^2-a^2-(L-x)^2)}{6 L EI}\ (x\ge a).

    Parameters
    ----------
    length : float
        Span ``L`` [m].
    flexural_rigidity : float
        ``EI`` [N m^2].
    station : float
        Section ``x`` [m], ``0 <= x <= L``.
    positions : array_like of float
        Load positions ``a`` [m], ``0 <= a <= L``.
    response : {"displacement", "bending_moment"}
        See :func:`influence_line_pycba`.

    Returns
    -------
    numpy.ndarray
        Influence ordinates [m/N] or [N m/N], shape of ``positions``.
    """
    L, EI, x = float(length), float(flexural_rigidity), float(station)
    a = np.asarray(positions, dtype=float)
    b = L - a
    left = x <= a  # section left of (or under) the load
    if response == "bending_moment":
        return np.where(left, b * x / L, a * (L - x) / L)
    if response == "displacement":
        xr = L - x
        w_left = -b * x * (L**2 - b**2 - x**2) / (6.0 * L * EI)
        w_right = -a * xr * (L**2 - a**2 - xr**2) / (6.0 * L * EI)
        return np.where(left, w_left, w_right)
    raise ValueError("response must be 'displacement' or 'bending_moment'")


def vehicle_on_rigid_road_unilateral(
    mass,
    suspension_damping,
    suspension_stiffness,
    attachment,
    tyre_stiffness,
    tyre_damping,
    static_force,
    road,
    t_end,
    rtol=1e-11,
    atol=1e-13,
    max_step=1e-3,
):
    """A linear vehicle on a rigid road whose tyres cannot pull, by event detection.

    Equations (displacements from the static equilibrium, upward positive):

        M z̈ + C_s ż + K_s z = Aᵀ (P − W),
        P_c = W_c + k_c (r_c − a_c z) + c_c (ṙ_c − a_c ż)   while tyre c is on the road,
        P_c = 0                                               while it is in the air,

    with C_s, K_s the suspension (tyres excluded), A the tyre attachment rows, W the static
    tyre forces and r_c(t), ṙ_c(t) = ``road(t)`` (two arrays over the contacts) the road
    under each tyre.  A tyre leaves the road when its force P_c reaches zero falling and
    lands when the same expression reaches zero rising; ``scipy.integrate.solve_ivp``
    (DOP853) integrates between these events, which it locates to the tolerances.

    Returns
    -------
    list of (t_start, t_end, dense solution, flying flags)
        One segment per contact state; ``solution(t)`` gives (z, ż).
    """
    from scipy.integrate import solve_ivp

    M = np.asarray(mass, float)
    Minv = np.linalg.inv(M)
    Cs, Ks, A = (np.asarray(v, float) for v in (suspension_damping, suspension_stiffness, attachment))
    kt, ct, W = (np.asarray(v, float) for v in (tyre_stiffness, tyre_damping, static_force))
    nd = M.shape[0]

    def linear_force(t, y):
        r, rd = road(t)
        return W + kt * (r - A @ y[:nd]) + ct * (rd - A @ y[nd:])

    def rhs(t, y, flying):
        P = np.where(flying, 0.0, linear_force(t, y))
        acc = Minv @ (A.T @ (P - W) - Cs @ y[nd:] - Ks @ y[:nd])
        return np.concatenate([y[nd:], acc])

    t, y = 0.0, np.zeros(2 * nd)
    flying = np.zeros(W.size, bool)
    segments = []
    while t < t_end:
        events = []
        for c in range(W.size):

            def ev(tt, yy, fl=None, c=c):
                return linear_force(tt, yy)[c]

            ev.terminal = True
            ev.direction = 1 if flying[c] else -1
            events.append(ev)
        sol = solve_ivp(
            rhs,
            (t, t_end),
            y,
            method="DOP853",
            args=(flying.copy(),),
            events=events,
            rtol=rtol,
            atol=atol,
            max_step=max_step,
            dense_output=True,
        )
        hit = [c for c in range(W.size) if sol.t_events[c].size]
        if sol.status == 1 and hit:
            c = min(hit, key=lambda k: sol.t_events[k][0])
            t_next = float(sol.t_events[c][0])
            segments.append((t, t_next, sol.sol, flying.copy()))
            y = sol.sol(t_next)
            flying[c] = not flying[c]
            t = t_next
        else:
            segments.append((t, t_end, sol.sol, flying.copy()))
            break
    return segments


def vehicle_on_rigid_road_leaf_springs(
    mass,
    suspension_damping,
    suspension_stiffness,
    attachment,
    tyre_stiffness,
    tyre_damping,
    static_force,
    leaf_rows,
    leaf_friction,
    leaf_beta,
    road,
    t_end,
    rtol=1e-10,
    atol=1e-12,
    max_step=2e-4,
):
    """A vehicle with multi-leaf springs on a rigid road, its friction forces as ODE states.

    Equations (displacements from the static equilibrium, upward positive; tyres attached):

        M z̈ + C_s ż + K_s z + Lᵀ r = Aᵀ (P − W),
        P = W + k_t (r_road − A z) + c_t (ṙ_road − A ż),
        ṙ_e = (F_f,e δ̇_e − r_e |δ̇_e|) / β_e,   δ̇ = L ż,

    the rate form of Fancher's leaf-spring law (bridgevbi.vehicles.leaf_spring, eq. 3),
    written here from the law's definition, not from the package: each element's tension
    is k δ + c δ̇ + r, and r closes on ±F_f at the rate |δ̇| / β.  C_s, K_s hold the
    suspension's linear parts (tyres excluded), L the elements' extension rows.
    ``scipy.integrate.solve_ivp`` (DOP853) with a small ``max_step``, since |δ̇| has a kink
    at each reversal.

    Returns
    -------
    callable
        ``solution(t)`` giving (z, ż, r).
    """
    from scipy.integrate import solve_ivp

    M = np.asarray(mass, float)
    Minv = np.linalg.inv(M)
    Cs, Ks, A, L = (
        np.asarray(v, float) for v in (suspension_damping, suspension_stiffness, attachment, leaf_rows)
    )
    kt, ct, W = (np.asarray(v, float) for v in (tyre_stiffness, tyre_damping, static_force))
    ff, beta = np.asarray(leaf_friction, float), np.asarray(leaf_beta, float)
    nd, ne = M.shape[0], ff.size

    def rhs(t, y):
        z, zd, r = y[:nd], y[nd : 2 * nd], y[2 * nd :]
        road_r, road_rd = road(t)
        P = W + kt * (road_r - A @ z) + ct * (road_rd - A @ zd)
        acc = Minv @ (A.T @ (P - W) - Cs @ zd - Ks @ z - L.T @ r)
        dd = L @ zd
        return np.concatenate([zd, acc, (ff * dd - r * np.abs(dd)) / beta])

    sol = solve_ivp(
        rhs,
        (0.0, t_end),
        np.zeros(2 * nd + ne),
        method="DOP853",
        rtol=rtol,
        atol=atol,
        max_step=max_step,
        dense_output=True,
    )
    assert sol.success, sol.message
    return lambda t: (sol.sol(t)[:nd], sol.sol(t)[nd : 2 * nd], sol.sol(t)[2 * nd :])


def vehicle_on_modal_deck(
    mass,
    suspension_damping,
    suspension_stiffness,
    attachment,
    tyre_stiffness,
    tyre_damping,
    static_force,
    contacts,
    omega,
    zeta,
    t_end,
    rtol=1e-10,
    atol=1e-14,
    max_step=5e-4,
):
    """A linear vehicle whose tyres stay attached to a modal deck, by ``solve_ivp`` (DOP853).

    Equations (displacements from the static equilibrium on a flat rigid road; each
    contact c a tyre, vertical or lateral, on the deck's ordinates φ_c(t) of its line):

        M z̈ + C_s ż + K_s z = Aᵀ (P − W),
        q̈ + 2ζω q̇ + ω² q = −Σ_c φ_c P_c,
        P_c = W_c + k_c (u_c − a_c z) + c_c (u̇_c − a_c ż),
        u_c = φ_c · q + r_c,   u̇_c = φ_c · q̇ + v φ'_c · q + ṙ_c,

    with ``contacts(t)`` giving (φ (C, n), v φ' (C, n), r (C,), ṙ (C,)) at time t: the
    mode ordinates under each contact (zero off the deck), their time rate from the
    motion, and the road under it.  Starts at rest (the vehicle off the deck on a flat road).

    Returns
    -------
    (solution, force)
        ``solution(t)`` gives (z, ż, q, q̇) stacked; ``force(t, y)`` the contact forces P.
    """
    from scipy.integrate import solve_ivp

    M = np.asarray(mass, float)
    Minv = np.linalg.inv(M)
    Cs, Ks, A = (np.asarray(v, float) for v in (suspension_damping, suspension_stiffness, attachment))
    kt, ct, W = (np.asarray(v, float) for v in (tyre_stiffness, tyre_damping, static_force))
    omega, zeta = np.asarray(omega, float), np.asarray(zeta, float)
    nd, nm = M.shape[0], omega.size

    def force(t, y):
        z, zd, q, qd = y[:nd], y[nd : 2 * nd], y[2 * nd : 2 * nd + nm], y[2 * nd + nm :]
        phi, vdphi, r, rd = contacts(t)
        u = phi @ q + r
        ud = phi @ qd + vdphi @ q + rd
        return W + kt * (u - A @ z) + ct * (ud - A @ zd)

    def rhs(t, y):
        z, zd, q, qd = y[:nd], y[nd : 2 * nd], y[2 * nd : 2 * nd + nm], y[2 * nd + nm :]
        P = force(t, y)
        phi = contacts(t)[0]
        zdd = Minv @ (A.T @ (P - W) - Cs @ zd - Ks @ z)
        qdd = -phi.T @ P - 2 * zeta * omega * qd - omega**2 * q
        return np.concatenate([zd, zdd, qd, qdd])

    sol = solve_ivp(
        rhs,
        (0.0, t_end),
        np.zeros(2 * (nd + nm)),
        method="DOP853",
        rtol=rtol,
        atol=atol,
        max_step=max_step,
        dense_output=True,
    )
    assert sol.success, sol.message
    return sol.sol, force
