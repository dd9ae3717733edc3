"""The compiled time-stepping loops of the ``coupled`` and ``iterative`` solvers.

Numba (``cache=True``, compiled once per machine and kept in ``__pycache__``) runs the loops
of :mod:`bridgevbi.solve.solvers` over flat arrays: vehicles' matrices are stored block by
block with pointer arrays (``dof_ptr``, ``con_ptr``, ``mat_ptr``), so that a step visits
only the vehicles on the road.  The equations are those of the :mod:`bridgevbi.solve.solvers`
docstring (TVDUM, Li et al. 2018, eq. 5–19); every function here is a piece of one step.
``fastmath`` is off except in the small dense Gauss solve, whose result does not depend on
the order of its additions beyond round-off.
"""

from __future__ import annotations

import numba
import numpy as np

_JIT = dict(cache=True, nogil=True, fastmath=False)


@numba.njit(**_JIT)
def _locate(grid, x):
    """Index i with grid[i] <= x < grid[i+1] (binary search), or -1 off the deck."""
    n = grid.size
    if x < grid[0] or x > grid[n - 1]:
        return -1
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if grid[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo


@numba.njit(**_JIT)
def _shape_at(grid, shape, slope, lane, x, phi, dphi):
    """Cubic Hermite mode ordinates φ(x) and slopes φ'(x); returns False off the deck."""
    i = _locate(grid, x)
    nm = phi.size
    if i < 0:
        for m in range(nm):
            phi[m] = 0.0
            dphi[m] = 0.0
        return False
    h = grid[i + 1] - grid[i]
    s = (x - grid[i]) / h
    s2 = s * s
    s3 = s2 * s
    h00 = 2 * s3 - 3 * s2 + 1
    h10 = (s3 - 2 * s2 + s) * h
    h01 = -2 * s3 + 3 * s2
    h11 = (s3 - s2) * h
    d00 = (6 * s2 - 6 * s) / h
    d10 = 3 * s2 - 4 * s + 1
    d01 = (-6 * s2 + 6 * s) / h
    d11 = 3 * s2 - 2 * s
    for m in range(nm):
        a0 = shape[lane, i, m]
        b0 = slope[lane, i, m]
        a1 = shape[lane, i + 1, m]
        b1 = slope[lane, i + 1, m]
        phi[m] = h00 * a0 + h10 * b0 + h01 * a1 + h11 * b1
        dphi[m] = d00 * a0 + d10 * b0 + d01 * a1 + d11 * b1
    return True


@numba.njit(**_JIT)
def _road_at(x0, dx, elev, lane, x):
    """Road elevation r [m] and slope r' [-] (piecewise-linear interpolation)."""
    n = elev.shape[1]
    f = (x - x0) / dx
    i = int(np.floor(f))
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    w = f - i
    r0 = elev[lane, i]
    r1 = elev[lane, i + 1]
    return r0 + w * (r1 - r0), (r1 - r0) / dx


@numba.njit(**_JIT)
def _kinematics(n, V, active, con_ptr, xf, vf, direction, lane, coff, grid, shape, slope,
                rx0, rdx, relev, phi, dphi, onb, rr, rs, vc):
    """Mode ordinates, road elevation and slope, and velocity of every active contact."""
    for i in range(V):
        if not active[n, i]:
            continue
        for c in range(con_ptr[i], con_ptr[i + 1]):
            x_c = xf[n, i] + direction[i] * coff[c]
            vc[c] = vf[n, i]
            onb[c] = _shape_at(grid, shape, slope, lane[i], x_c, phi[c], dphi[c])
            rr[c], rs[c] = _road_at(rx0, rdx, relev, lane[i], x_c)


@numba.njit(**_JIT)
def _activate(i, n, qrow, qdrow, phi, dphi, rr, rs, vc, dof_ptr, con_ptr, mat_ptr, amat_ptr,
              Kinv, Minv, Af, ck, cc, W, z, zd, zdd, P, u, ud, tmp):
    """Put vehicle i in static equilibrium on the ground under its wheels at t_n.

    z = K⁻¹ Aᵀ k_t u (the preload carries W), ż = 0, z̈ = M⁻¹ Aᵀ c_t u̇ (dampers feel
    the ground velocity at once), P = W + k_t (u − A z) + c_t u̇.
    """
    nm = qrow.size
    d0, d1 = dof_ptr[i], dof_ptr[i + 1]
    nd = d1 - d0
    c0, c1 = con_ptr[i], con_ptr[i + 1]
    mo = mat_ptr[i]
    ao = amat_ptr[i]
    for c in range(c0, c1):
        w = 0.0
        wd = 0.0
        for m in range(nm):
            w += phi[c, m] * qrow[m]
            wd += phi[c, m] * qdrow[m] + vc[c] * dphi[c, m] * qrow[m]
        u[c] = w + rr[c]
        ud[c] = wd + vc[c] * rs[c]
    for s_ in range(nd):
        acc = 0.0
        for c in range(c0, c1):
            acc += Af[ao + (c - c0) * nd + s_] * ck[c] * u[c]
        tmp[d0 + s_] = acc
    for r_ in range(nd):
        acc = 0.0
        for s_ in range(nd):
            acc += Kinv[mo + r_ * nd + s_] * tmp[d0 + s_]
        z[d0 + r_] = acc
        zd[d0 + r_] = 0.0
    for s_ in range(nd):
        acc = 0.0
        for c in range(c0, c1):
            acc += Af[ao + (c - c0) * nd + s_] * cc[c] * ud[c]
        tmp[d0 + s_] = acc
    for r_ in range(nd):
        acc = 0.0
        for s_ in range(nd):
            acc += Minv[mo + r_ * nd + s_] * tmp[d0 + s_]
        zdd[d0 + r_] = acc
    for c in range(c0, c1):
        az = 0.0
        for s_ in range(nd):
            az += Af[ao + (c - c0) * nd + s_] * z[d0 + s_]
        P[n, c] = W[c] + ck[c] * (u[c] - az) + cc[c] * ud[c]


@numba.njit(**_JIT)
def _store(n, V, active, dof_ptr, z, zd, zdd, Z, Zd, Zdd):
    for i in range(V):
        if active[n, i]:
            for d in range(dof_ptr[i], dof_ptr[i + 1]):
                Z[n, d] = z[d]
                Zd[n, d] = zd[d]
                Zdd[n, d] = zdd[d]


@numba.njit(**_JIT)
def _initial_state(nm, V, NC, omega, active, con_ptr, cmat_ptr, dof_ptr, mat_ptr, amat_ptr,
                   phi, dphi, onb, rr, rs, vc, Ys, Kinv, Minv, Af, ck, cc, W,
                   q, qdd, z, zd, zdd, P, u, ud, tmp, Zm):
    """Coupled static equilibrium of bridge and vehicles at t = 0 (eq. 2 with a0 = a1 = 0)."""
    L = np.zeros((nm, nm))
    rhs = np.zeros(nm)
    for r_ in range(nm):
        L[r_, r_] = omega[r_] * omega[r_]
    for i in range(V):
        if not active[0, i]:
            continue
        c0, c1 = con_ptr[i], con_ptr[i + 1]
        nc = c1 - c0
        co = cmat_ptr[i]
        for c in range(c0, c1):
            if not onb[c]:
                continue
            pc = W[c]
            for cp in range(c0, c1):
                pc += Ys[co + (c - c0) * nc + (cp - c0)] * ck[cp] * rr[cp]
            for m in range(nm):
                rhs[m] -= phi[c, m] * pc
                Zm[c, m] = 0.0
            for cp in range(c0, c1):
                if onb[cp]:
                    y = Ys[co + (c - c0) * nc + (cp - c0)] * ck[cp]
                    for m in range(nm):
                        Zm[c, m] += y * phi[cp, m]
            for r_ in range(nm):
                for s_ in range(nm):
                    L[r_, s_] += phi[c, r_] * Zm[c, s_]
    sol = np.linalg.solve(L, rhs)
    qd0 = np.zeros(nm)
    for m in range(nm):
        q[0, m] = sol[m]
    for i in range(V):
        if active[0, i]:
            _activate(i, 0, q[0], qd0, phi, dphi, rr, rs, vc, dof_ptr, con_ptr, mat_ptr,
                      amat_ptr, Kinv, Minv, Af, ck, cc, W, z, zd, zdd, P, u, ud, tmp)
    for m in range(nm):
        f = 0.0
        for i in range(V):
            if active[0, i]:
                for c in range(con_ptr[i], con_ptr[i + 1]):
                    if onb[c]:
                        f -= phi[c, m] * P[0, c]
        qdd[0, m] = f - omega[m] * omega[m] * q[0, m]


@numba.njit(**_JIT)
def _vehicle_history(i, z, zd, zdd, Mf, Cf, Khinv, mo, d0, nd, a, b, tmp):
    """b = M(a0 z + a2 ż + a3 z̈) + C(a1 z + a4 ż + a5 z̈) and tmp = K̂⁻¹ b."""
    for r_ in range(nd):
        acc = 0.0
        for s_ in range(nd):
            zz = z[d0 + s_]
            zv = zd[d0 + s_]
            za = zdd[d0 + s_]
            acc += Mf[mo + r_ * nd + s_] * (a[0] * zz + a[2] * zv + a[3] * za) + \
                Cf[mo + r_ * nd + s_] * (a[1] * zz + a[4] * zv + a[5] * za)
        b[d0 + r_] = acc
    for r_ in range(nd):
        acc = 0.0
        for s_ in range(nd):
            acc += Khinv[mo + r_ * nd + s_] * b[d0 + s_]
        tmp[d0 + r_] = acc


@numba.njit(**_JIT)
def _vehicle_update(z, zd, zdd, Khinv, Af, mo, ao, d0, nd, c0, c1, a, b, e, tmp):
    """Solve K̂ z = b + Aᵀ e and apply the Newmark updates of ż, z̈."""
    for s_ in range(nd):
        acc = b[d0 + s_]
        for c in range(c0, c1):
            acc += Af[ao + (c - c0) * nd + s_] * e[c]
        tmp[d0 + s_] = acc
    for r_ in range(nd):
        acc = 0.0
        for s_ in range(nd):
            acc += Khinv[mo + r_ * nd + s_] * tmp[d0 + s_]
        zo = z[d0 + r_]
        zdd_new = a[0] * (acc - zo) - a[2] * zd[d0 + r_] - a[3] * zdd[d0 + r_]
        zd_new = a[1] * (acc - zo) - a[4] * zd[d0 + r_] - a[5] * zdd[d0 + r_]
        z[d0 + r_] = acc
        zd[d0 + r_] = zd_new
        zdd[d0 + r_] = zdd_new


@numba.njit(cache=True, nogil=True, fastmath=True)
def _gauss_solve(L, rhs, out):
    """Solve L x = rhs by Gaussian elimination with partial pivoting; L, rhs overwritten.

    Written out rather than numpy.linalg.solve because that call converts and copies the
    matrix every step; with row slices the elimination vectorises and takes about 10 us for
    50 modes against 15 us for LAPACK here (benchmarks/bench_solver.py).  fastmath only
    licenses vector reassociation of these sums.
    """
    n = rhs.size
    for k in range(n):
        piv = k
        big = abs(L[k, k])
        for i in range(k + 1, n):
            if abs(L[i, k]) > big:
                big = abs(L[i, k])
                piv = i
        if piv != k:
            for j in range(k, n):
                t = L[k, j]
                L[k, j] = L[piv, j]
                L[piv, j] = t
            t = rhs[k]
            rhs[k] = rhs[piv]
            rhs[piv] = t
        inv = 1.0 / L[k, k]
        rk = rhs[k]
        rowk = L[k, k + 1:]
        for i in range(k + 1, n):
            f = L[i, k] * inv
            if f != 0.0:
                rowi = L[i, k + 1:]
                for j in range(rowi.size):
                    rowi[j] -= f * rowk[j]
                rhs[i] -= f * rk
    for k in range(n - 1, -1, -1):
        acc = rhs[k]
        for j in range(k + 1, n):
            acc -= L[k, j] * out[j]
        out[k] = acc / L[k, k]


@numba.njit(**_JIT)
def _histories(n_steps, nm, NC, ND, store_vehicle):
    """Output arrays of the kernels (vehicle histories only when kept)."""
    nz = n_steps if store_vehicle else 1
    nd = ND if store_vehicle else 0
    return (np.zeros((n_steps, nm)), np.zeros((n_steps, nm)), np.zeros((n_steps, nm)),
            np.full((nz, nd), np.nan), np.full((nz, nd), np.nan), np.full((nz, nd), np.nan),
            np.full((n_steps, NC), np.nan), np.ones(n_steps, dtype=np.int64))


@numba.njit(**_JIT)
def _bridge_history(n, q, qd, qdd, a, zeta, omega, hq, rhs):
    """Newmark history terms of the modal equations for the step t_{n-1} → t_n.

    rhs = (a0 q + a2 q̇ + a3 q̈) + 2ζω (a1 q + a4 q̇ + a5 q̈) and hq with q̇_n = a1 q_n + hq.
    """
    for m in range(omega.size):
        qo = q[n - 1, m]
        qv = qd[n - 1, m]
        qa = qdd[n - 1, m]
        hq[m] = -a[1] * qo - a[4] * qv - a[5] * qa
        rhs[m] = (a[0] * qo + a[2] * qv + a[3] * qa) + \
            2.0 * zeta[m] * omega[m] * (a[1] * qo + a[4] * qv + a[5] * qa)


@numba.njit(**_JIT)
def _coupled_kernel(n_steps, a, grid, shape, slope, omega, zeta, rx0, rdx, relev, lane, xf,
                    vf, direction, active, dof_ptr, con_ptr, mat_ptr, cmat_ptr, amat_ptr,
                    Mf, Cf, Minv, Kinv, Khinv, Af, Yf, Ys, coff, ck, cc, W, store_vehicle):
    nm = omega.size
    V = lane.size
    NC = coff.size
    ND = dof_ptr[V]
    q, qd, qdd, Z, Zd, Zdd, P, iters = _histories(n_steps, nm, NC, ND, store_vehicle)
    z = np.zeros(ND)
    zd = np.zeros(ND)
    zdd = np.zeros(ND)
    phi = np.zeros((NC, nm))
    dphi = np.zeros((NC, nm))
    onb = np.zeros(NC, dtype=np.bool_)
    rr = np.zeros(NC)
    rs = np.zeros(NC)
    vc = np.zeros(NC)
    u = np.zeros(NC)
    ud = np.zeros(NC)
    e0 = np.zeros(NC)
    ev = np.zeros(NC)
    p0 = np.zeros(NC)
    Em = np.zeros((NC, nm))
    Zm = np.zeros((NC, nm))
    b = np.zeros(ND)
    tmp = np.zeros(ND)
    L = np.zeros((nm, nm))
    rhs = np.zeros(nm)
    hq = np.zeros(nm)
    sol = np.zeros(nm)
    PhiOn = np.zeros((NC, nm))
    ZOn = np.zeros((NC, nm))
    kb = omega * omega + a[0] + a[1] * 2.0 * zeta * omega

    _kinematics(0, V, active, con_ptr, xf, vf, direction, lane, coff, grid, shape, slope,
                rx0, rdx, relev, phi, dphi, onb, rr, rs, vc)
    _initial_state(nm, V, NC, omega, active, con_ptr, cmat_ptr, dof_ptr, mat_ptr, amat_ptr,
                   phi, dphi, onb, rr, rs, vc, Ys, Kinv, Minv, Af, ck, cc, W,
                   q, qdd, z, zd, zdd, P, u, ud, tmp, Zm)
    if store_vehicle:
        _store(0, V, active, dof_ptr, z, zd, zdd, Z, Zd, Zdd)

    for n in range(1, n_steps):
        _kinematics(n, V, active, con_ptr, xf, vf, direction, lane, coff, grid, shape, slope,
                    rx0, rdx, relev, phi, dphi, onb, rr, rs, vc)
        _bridge_history(n, q, qd, qdd, a, zeta, omega, hq, rhs)
        nb = 0  # contacts on the deck this step, gathered in PhiOn and ZOn
        for i in range(V):
            if not active[n, i]:
                continue
            if not active[n - 1, i]:
                _activate(i, n, q[n - 1], qd[n - 1], phi, dphi, rr, rs, vc, dof_ptr, con_ptr,
                          mat_ptr, amat_ptr, Kinv, Minv, Af, ck, cc, W, z, zd, zdd, P, u, ud,
                          tmp)
                continue
            d0 = dof_ptr[i]
            nd = dof_ptr[i + 1] - d0
            c0, c1 = con_ptr[i], con_ptr[i + 1]
            nc = c1 - c0
            mo, ao, co = mat_ptr[i], amat_ptr[i], cmat_ptr[i]
            _vehicle_history(i, z, zd, zdd, Mf, Cf, Khinv, mo, d0, nd, a, b, tmp)
            any_on = False
            for c in range(c0, c1):
                s_val = 0.0
                hz = 0.0
                for s_ in range(nd):
                    arow = Af[ao + (c - c0) * nd + s_]
                    s_val += arow * tmp[d0 + s_]
                    hz += arow * (-a[1] * z[d0 + s_] - a[4] * zd[d0 + s_] - a[5] * zdd[d0 + s_])
                p0[c] = W[c] - (ck[c] + a[1] * cc[c]) * s_val - cc[c] * hz
                e = ck[c] * rr[c] + cc[c] * vc[c] * rs[c]
                if onb[c]:
                    any_on = True
                    ph = 0.0
                    kk = ck[c] + a[1] * cc[c]
                    cv = cc[c] * vc[c]
                    for m in range(nm):
                        ph += phi[c, m] * hq[m]
                        Em[c, m] = kk * phi[c, m] + cv * dphi[c, m]
                    e += cc[c] * ph
                e0[c] = e
            if not any_on:
                continue
            for c in range(c0, c1):
                if not onb[c]:
                    continue
                pc = p0[c]
                for cp in range(c0, c1):
                    pc += Yf[co + (c - c0) * nc + (cp - c0)] * e0[cp]
                for m in range(nm):
                    rhs[m] -= phi[c, m] * pc
                    Zm[c, m] = 0.0
                for cp in range(c0, c1):
                    if onb[cp]:
                        y = Yf[co + (c - c0) * nc + (cp - c0)]
                        for m in range(nm):
                            Zm[c, m] += y * Em[cp, m]
                for m in range(nm):
                    PhiOn[nb, m] = phi[c, m]
                    ZOn[nb, m] = Zm[c, m]
                nb += 1
        if nb > 0:
            # K̂_B + Σ_c φ_c ⊗ (Y E)_c as one matrix product (BLAS)
            np.dot(PhiOn[:nb].T, ZOn[:nb], L)
            for m in range(nm):
                L[m, m] += kb[m]
            _gauss_solve(L, rhs, sol)
        else:
            for m in range(nm):
                sol[m] = rhs[m] / kb[m]
        for m in range(nm):
            q[n, m] = sol[m]
            qdd[n, m] = a[0] * (sol[m] - q[n - 1, m]) - a[2] * qd[n - 1, m] - a[3] * qdd[n - 1, m]
            qd[n, m] = a[1] * sol[m] + hq[m]
        for i in range(V):
            if not active[n, i] or not active[n - 1, i]:
                continue
            d0 = dof_ptr[i]
            nd = dof_ptr[i + 1] - d0
            c0, c1 = con_ptr[i], con_ptr[i + 1]
            nc = c1 - c0
            mo, ao, co = mat_ptr[i], amat_ptr[i], cmat_ptr[i]
            for c in range(c0, c1):
                e = e0[c]
                if onb[c]:
                    for m in range(nm):
                        e += Em[c, m] * sol[m]
                ev[c] = e
            for c in range(c0, c1):
                pc = p0[c]
                for cp in range(c0, c1):
                    pc += Yf[co + (c - c0) * nc + (cp - c0)] * ev[cp]
                P[n, c] = pc
            _vehicle_update(z, zd, zdd, Khinv, Af, mo, ao, d0, nd, c0, c1, a, b, ev, tmp)
        if store_vehicle:
            _store(n, V, active, dof_ptr, z, zd, zdd, Z, Zd, Zdd)
    return q, qd, qdd, Z, Zd, Zdd, P, iters


@numba.njit(**_JIT)
def _iterative_kernel(n_steps, a, grid, shape, slope, omega, zeta, rx0, rdx, relev, lane, xf,
                      vf, direction, active, dof_ptr, con_ptr, mat_ptr, cmat_ptr, amat_ptr,
                      Mf, Cf, Minv, Kinv, Khinv, Af, Yf, Ys, coff, ck, cc, W, store_vehicle,
                      tolerance, max_iterations):
    nm = omega.size
    V = lane.size
    NC = coff.size
    ND = dof_ptr[V]
    q, qd, qdd, Z, Zd, Zdd, P, iters = _histories(n_steps, nm, NC, ND, store_vehicle)
    z = np.zeros(ND)
    zd = np.zeros(ND)
    zdd = np.zeros(ND)
    zt = np.zeros(ND)
    zdt = np.zeros(ND)
    zddt = np.zeros(ND)
    phi = np.zeros((NC, nm))
    dphi = np.zeros((NC, nm))
    onb = np.zeros(NC, dtype=np.bool_)
    rr = np.zeros(NC)
    rs = np.zeros(NC)
    vc = np.zeros(NC)
    u = np.zeros(NC)
    ud = np.zeros(NC)
    ev = np.zeros(NC)
    wc = np.zeros(NC)
    Zm = np.zeros((NC, nm))
    b = np.zeros(ND)
    tmp = np.zeros(ND)
    rhs = np.zeros(nm)
    hq = np.zeros(nm)
    qk = np.zeros(nm)
    kb = omega * omega + a[0] + a[1] * 2.0 * zeta * omega

    _kinematics(0, V, active, con_ptr, xf, vf, direction, lane, coff, grid, shape, slope,
                rx0, rdx, relev, phi, dphi, onb, rr, rs, vc)
    _initial_state(nm, V, NC, omega, active, con_ptr, cmat_ptr, dof_ptr, mat_ptr, amat_ptr,
                   phi, dphi, onb, rr, rs, vc, Ys, Kinv, Minv, Af, ck, cc, W,
                   q, qdd, z, zd, zdd, P, u, ud, tmp, Zm)
    if store_vehicle:
        _store(0, V, active, dof_ptr, z, zd, zdd, Z, Zd, Zdd)

    for n in range(1, n_steps):
        _kinematics(n, V, active, con_ptr, xf, vf, direction, lane, coff, grid, shape, slope,
                    rx0, rdx, relev, phi, dphi, onb, rr, rs, vc)
        _bridge_history(n, q, qd, qdd, a, zeta, omega, hq, rhs)
        for m in range(nm):
            qk[m] = q[n - 1, m]  # first estimate: the deck as it was at t_n
        for i in range(V):
            if active[n, i] and not active[n - 1, i]:
                _activate(i, n, q[n - 1], qd[n - 1], phi, dphi, rr, rs, vc, dof_ptr, con_ptr,
                          mat_ptr, amat_ptr, Kinv, Minv, Af, ck, cc, W, z, zd, zdd, P, u, ud,
                          tmp)
        for c in range(NC):
            w = 0.0
            for m in range(nm):
                w += phi[c, m] * qk[m]
            wc[c] = w
        k = 0
        while True:
            k += 1
            # vehicles on the current estimate of the deck
            for i in range(V):
                if not active[n, i] or not active[n - 1, i]:
                    continue
                d0 = dof_ptr[i]
                nd = dof_ptr[i + 1] - d0
                c0, c1 = con_ptr[i], con_ptr[i + 1]
                mo, ao = mat_ptr[i], amat_ptr[i]
                for d in range(d0, d0 + nd):
                    zt[d] = z[d]
                    zdt[d] = zd[d]
                    zddt[d] = zdd[d]
                _vehicle_history(i, zt, zdt, zddt, Mf, Cf, Khinv, mo, d0, nd, a, b, tmp)
                for c in range(c0, c1):
                    wdot = 0.0
                    for m in range(nm):
                        wdot += phi[c, m] * (a[1] * qk[m] + hq[m]) + vc[c] * dphi[c, m] * qk[m]
                    u[c] = wc[c] + rr[c]
                    ud[c] = wdot + vc[c] * rs[c]
                    ev[c] = ck[c] * u[c] + cc[c] * ud[c]
                _vehicle_update(zt, zdt, zddt, Khinv, Af, mo, ao, d0, nd, c0, c1, a, b, ev, tmp)
                for c in range(c0, c1):
                    az = 0.0
                    azd = 0.0
                    for s_ in range(nd):
                        arow = Af[ao + (c - c0) * nd + s_]
                        az += arow * zt[d0 + s_]
                        azd += arow * zdt[d0 + s_]
                    P[n, c] = W[c] - ck[c] * (az - u[c]) - cc[c] * (azd - ud[c])
            # bridge under these forces (uncoupled modal equations)
            for m in range(nm):
                f = rhs[m]
                for i in range(V):
                    if active[n, i]:
                        for c in range(con_ptr[i], con_ptr[i + 1]):
                            if onb[c]:
                                f -= phi[c, m] * P[n, c]
                qk[m] = f / kb[m]
            change = 0.0
            for i in range(V):
                if active[n, i]:
                    for c in range(con_ptr[i], con_ptr[i + 1]):
                        if onb[c]:
                            w = 0.0
                            for m in range(nm):
                                w += phi[c, m] * qk[m]
                            change = max(change, abs(w - wc[c]))
                            wc[c] = w
            if change <= tolerance or k >= max_iterations:
                break
        # a step stopped by the cap, not by the tolerance, is stored negative (undone below)
        iters[n] = k if change <= tolerance else -k
        for i in range(V):
            if active[n, i] and active[n - 1, i]:
                for d in range(dof_ptr[i], dof_ptr[i + 1]):
                    z[d] = zt[d]
                    zd[d] = zdt[d]
                    zdd[d] = zddt[d]
        for m in range(nm):
            q[n, m] = qk[m]
            qdd[n, m] = a[0] * (qk[m] - q[n - 1, m]) - a[2] * qd[n - 1, m] - a[3] * qdd[n - 1, m]
            qd[n, m] = a[1] * qk[m] + hq[m]
        if store_vehicle:
            _store(n, V, active, dof_ptr, z, zd, zdd, Z, Zd, Zdd)
    return q, qd, qdd, Z, Zd, Zdd, P, iters
