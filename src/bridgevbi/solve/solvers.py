"""Time integration of the coupled vehicle–bridge equations.

Three methods share one interface (a :class:`Problem` in, a :class:`SolverResult` out) and
are chosen by name from :data:`SOLVERS`:

``coupled`` (default)
    The time-variant dimension updating method (TVDUM, Li et al. 2018, eq. 5–19): the
    bridge in modal coordinates and every vehicle in physical coordinates are integrated
    together with Newmark's method, without iteration within a step.  Instead of
    assembling the full matrix of dimension N_modes + Σ n_dof(t) and re-sizing it as
    vehicles enter and leave, each vehicle is condensed onto the modal equations.  With the
    Newmark relations, vehicle i's equations at t_{n+1} read K̂_i z = b_i + A_iᵀ e_i with
    K̂_i = K_i + a0 M_i + a1 C_i constant, and its contact forces become

        P_i = p0_i + Y_i e_i,      Y_i = I − diag(k_t + a1 c_t) A_i K̂_i⁻¹ A_iᵀ           (1)

    where e_c = k_t u_c + c_t u̇_c is linear in the modal coordinates through
    u_c = φ(x_c)·q + r(x_c) and u̇_c = φ(x_c)·q̇ + ẋ_c φ'(x_c)·q + ẋ_c r'(x_c).  The modal
    equations then take the condensed form

        [K̂_B + Σ_c φ_c ⊗ (Y E)_c] q_{n+1} = b_B − Σ_c φ_c (p0 + Y e0)_c                   (2)

    an N_modes × N_modes solve whatever the traffic; Y_i and K̂_i⁻¹ are computed once per
    vehicle, so a step costs O(N_contacts·N_modes² + N_modes³) and grows linearly with the
    number of vehicles on the bridge.  The result is the same as solving the full coupled
    system (exact static condensation of the vehicle DOFs).
``iterative``
    The separated method the TVDUM paper compares with: at every step the vehicles are
    solved for the current estimate of the deck displacement under their wheels, the
    bridge for the resulting contact forces, and so on until the deck displacement at
    every contact changes by less than ``tolerance`` [m] between two iterations.
``moving_force``
    The axles as constant forces W_c: no interaction, no vehicle dynamics.

Vehicles off the deck are integrated over the rigid road (φ = 0 there), so they reach the
bridge vibrating; a vehicle takes part from the step its leading axle passes the start of
the approach and is dropped when its trailing axle has left the exit approach.  When it
becomes active it is put in static equilibrium on the road under its wheels (on the deck
and the road at t = 0, coupled), so there is no drop transient.
"""

from __future__ import annotations

import time as _time
from dataclasses import replace

import numpy as np

from bridgevbi.solve.kernels import _coupled_kernel, _iterative_kernel
from bridgevbi.solve.newmark import NewmarkParameters
from bridgevbi.solve.problem import Problem, SolverResult


def _blocks(matrices):
    ptr = np.zeros(len(matrices) + 1, dtype=np.int64)
    for i, m in enumerate(matrices):
        ptr[i + 1] = ptr[i] + m.size
    flat = np.concatenate([m.ravel() for m in matrices]) if matrices else np.zeros(0)
    return ptr, np.ascontiguousarray(flat, dtype=float)


def vehicle_operators(models, constants):
    """Per-vehicle constant matrices of the condensed method, flattened.

    K̂ = K + a0 M + a1 C, S = A K̂⁻¹ Aᵀ, Y = I − diag(k_t + a1 c_t) S (eq. 1) and the static
    Y_s = I − diag(k_t) A K⁻¹ Aᵀ.
    """
    a0, a1 = constants[0], constants[1]
    kh_inv, k_inv, m_inv, Y, Ys = [], [], [], [], []
    for mdl in models:
        A = mdl.contact_attachment
        if mdl.n_dof:
            kh = mdl.stiffness + a0 * mdl.mass + a1 * mdl.damping
            khi = np.linalg.inv(kh)
            ki = np.linalg.inv(mdl.stiffness)
            mi = np.linalg.inv(mdl.mass)
        else:
            khi = ki = mi = np.zeros((0, 0))
        eye = np.eye(mdl.n_contacts)
        Y.append(eye - (mdl.contact_stiffness + a1 * mdl.contact_damping)[:, None] * (A @ khi @ A.T))
        Ys.append(eye - mdl.contact_stiffness[:, None] * (A @ ki @ A.T))
        kh_inv.append(khi)
        k_inv.append(ki)
        m_inv.append(mi)
    return kh_inv, k_inv, m_inv, Y, Ys


def _kernel_array(value) -> np.ndarray:
    """``value`` as a C-contiguous read-only view (no copy when it is already contiguous).

    numba compiles one version of a kernel per argument type, and the read-only flag is part
    of the type: a modal model or a road realization read from a cache is read-only, one
    built in place is not.  Passing every array read-only gives the study, the single event
    and :func:`bridgevbi.warmup.warm_up` the same compiled kernel, so it is compiled once per
    machine and loaded from numba's cache everywhere else.
    """
    view = np.ascontiguousarray(value).view()
    view.flags.writeable = False
    return view


def _run(kernel, problem: Problem, newmark: NewmarkParameters, models, store_vehicle, *extra):
    a = newmark.constants(problem.time_step)
    kh_inv, k_inv, m_inv, Y, Ys = vehicle_operators(models, a)
    mat_ptr, Mf = _blocks([m.mass for m in models])
    _, Cf = _blocks([m.damping for m in models])
    _, Minv = _blocks(m_inv)
    _, Kinv = _blocks(k_inv)
    _, Khinv = _blocks(kh_inv)
    cmat_ptr, Yf = _blocks(Y)
    _, Ysf = _blocks(Ys)
    amat_ptr, Af = _blocks([m.contact_attachment for m in models])
    arrays = tuple(_kernel_array(v) for v in (
        a, problem.grid_x, problem.mode_shape, problem.mode_slope, problem.omega, problem.zeta))
    rest = tuple(_kernel_array(v) for v in (
        problem.road_elevation, problem.lane, problem.front_position, problem.front_velocity,
        problem.direction, problem.active, problem.dof_ptr, problem.con_ptr, mat_ptr, cmat_ptr,
        amat_ptr, Mf, Cf, Minv, Kinv, Khinv, Af, Yf, Ysf, problem.contact_offset,
        problem.contact_stiffness, problem.contact_damping, problem.static_force))
    start = _time.perf_counter()
    out = kernel(int(problem.n_steps), *arrays, float(problem.road_x0), float(problem.road_dx),
                 *rest, bool(store_vehicle), *extra)
    wall = _time.perf_counter() - start
    return SolverResult(*out, wall_time=wall, converged=np.ones(int(problem.n_steps), dtype=bool))


def solve_coupled(problem, models, newmark=NewmarkParameters(), store_vehicle=True, **_):
    """Fully coupled, non-iterative condensed Newmark integration (TVDUM)."""
    return _run(_coupled_kernel, problem, newmark, models, store_vehicle)


def solve_iterative(problem, models, newmark=NewmarkParameters(), store_vehicle=True,
                    tolerance=1e-5, max_iterations=100, **_):
    """Separated bridge/vehicle solution iterated on the contact displacements.

    ``tolerance`` [m]: largest change of the deck displacement under any wheel between two
    iterations at which a step is accepted; ``max_iterations`` caps the iterations.
    """
    result = _run(_iterative_kernel, problem, newmark, models, store_vehicle, float(tolerance),
                  int(max_iterations))
    return replace(result, iterations=np.abs(result.iterations), converged=result.iterations > 0)


SOLVERS = {
    "coupled": solve_coupled,
    "iterative": solve_iterative,
    "moving_force": solve_coupled,  # the models are replaced by their static axle forces
}
"""Solver methods by name (``solver.method``)."""
