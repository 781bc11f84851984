"""Numba kernels of the gradient-deficient ANCF cable (METHODS.md section 10.3).

Global ordering of the unknowns: node-major, 6 per node,
``[x, y, z, dx/ds, dy/ds, dz/ds]`` (position, then slope with respect to the unstretched
arc length s).  Element ``e`` joins nodes ``e`` and ``e + 1``; its 12 unknowns are the
contiguous global entries ``6 e .. 6 e + 11`` in the order of the cubic Hermite shape
functions ``s1 (r0), s2 (r0'), s3 (r1), s4 (r1')``.  Every element matrix therefore lies in
a band of half-width 11; matrices are accumulated in LAPACK band storage
``ab[BAND + i - j, j] = A[i, j]`` with ``BAND = 11`` (``scipy.linalg.solve_banded((11, 11), ab, b)``).

All loads are per unit unstretched length and integrated by Gauss quadrature on
``xi_bar = s / l`` in [0, 1].

The kernels take the cable's data as a few named bundles (NamedTuples of arrays and
scalars, which numba passes as typed tuples): ``CableProperties`` and ``SeabedParameters``
built once per cable (``Cable.kernel_bundles()``), the ``GaussRule``, and the
``FluidKinematicsAtNodes`` evaluated per step.  Every field must keep its type (float64
arrays, C-contiguous; float / int / bool scalars) so that one compiled signature serves all
cables.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

BAND = 11
NGAUSS = 5

_gauss_x, _gauss_w = np.polynomial.legendre.leggauss(NGAUSS)
GAUSS_XI = 0.5 * (_gauss_x + 1.0)  # on [0, 1]
GAUSS_W = 0.5 * _gauss_w  # sums to 1

STRAIN_ENGINEERING = 0
STRAIN_GREEN_LAGRANGE = 1


class CableProperties(NamedTuple):
    """Per-element and per-node properties of one cable (n_elements elements, n_nodes nodes).

    element_length: unstretched element lengths (m), (n_elements,).
    EA: axial stiffness (N); EI: bending stiffness (N m^2); damping: internal damping,
        tension per unit strain rate (N s); all (n_elements,).
    no_compression: (n_elements,) bool, drop the elastic axial force in compression.
    strain_measure: STRAIN_ENGINEERING or STRAIN_GREEN_LAGRANGE (int).
    weight: submerged weight (N/m, acting along -z); mass_per_length (kg/m); (n_elements,).
    point_mass: (n_nodes,) kg; point_force: (n_nodes, 3) N (buoyancy minus weight of buoys).
    diameter: hydrodynamic diameter (m); cd_normal, cd_tangential, ca_normal, ca_tangential:
        Morison coefficients (-); all (n_elements,).
    fluid_density: kg/m^3 (0: no Morison loads).
    mass_damping: mass-proportional damping (1/s).
    """

    element_length: np.ndarray
    EA: np.ndarray
    EI: np.ndarray
    damping: np.ndarray
    no_compression: np.ndarray
    strain_measure: int
    weight: np.ndarray
    mass_per_length: np.ndarray
    point_mass: np.ndarray
    point_force: np.ndarray
    diameter: np.ndarray
    cd_normal: np.ndarray
    cd_tangential: np.ndarray
    ca_normal: np.ndarray
    ca_tangential: np.ndarray
    fluid_density: float
    mass_damping: float


class SeabedParameters(NamedTuple):
    """Plane seabed seen by the kernels (``moorfsi.mooring.seabed``).

    active: False for a cable without seabed (the other fields are then ignored).
    point: a point of the plane (m), (3,); normal: unit upward normal, (3,).
    stiffness: Pa/m and damping: Pa s/m (per unit length and diameter of cable).
    smoothing: penetration (m) over which the penalty force is blended in (C1 onset).
    friction_axial, friction_transverse: Coulomb coefficients (-).
    friction_velocity: creep velocity (m/s) below which friction is linear in the slip.
    """

    active: bool
    point: np.ndarray
    normal: np.ndarray
    stiffness: float
    damping: float
    smoothing: float
    friction_axial: float
    friction_transverse: float
    friction_velocity: float


class GaussRule(NamedTuple):
    """Quadrature on xi_bar = s / l in [0, 1]: points xi (-) and weights (-) summing to 1."""

    xi: np.ndarray
    weight: np.ndarray


class FluidKinematicsAtNodes(NamedTuple):
    """Undisturbed fluid velocity (m/s) and acceleration (m/s^2) at the cable nodes, both
    (n_nodes, 3).  New per-node fluid fields (e.g. a CFD pressure gradient) go here."""

    velocity: np.ndarray
    acceleration: np.ndarray


GAUSS_RULE = GaussRule(GAUSS_XI, GAUSS_W)
NO_SEABED = SeabedParameters(False, np.zeros(3), np.array([0.0, 0.0, 1.0]), 0.0, 0.0, 1.0, 0.0, 0.0, 1.0)


@njit(cache=True, inline="always")
def _saturate(ratio):
    """Regularised Coulomb factor: (clip(ratio, -1, 1), 1 where it is linear else 0)."""
    if ratio > 1.0:
        return 1.0, 0.0
    if ratio < -1.0:
        return -1.0, 0.0
    return ratio, 1.0


@njit(cache=True)
def hermite(x, length, s, ds, dds):
    """Cubic Hermite shapes at xi_bar = x: values s, d/ds (1/m), d2/ds2 (1/m^2)."""
    x2 = x * x
    x3 = x2 * x
    s[0] = 1.0 - 3.0 * x2 + 2.0 * x3
    s[1] = length * (x - 2.0 * x2 + x3)
    s[2] = 3.0 * x2 - 2.0 * x3
    s[3] = length * (x3 - x2)
    ds[0] = (-6.0 * x + 6.0 * x2) / length
    ds[1] = 1.0 - 4.0 * x + 3.0 * x2
    ds[2] = (6.0 * x - 6.0 * x2) / length
    ds[3] = 3.0 * x2 - 2.0 * x
    dds[0] = (-6.0 + 12.0 * x) / (length * length)
    dds[1] = (-4.0 + 6.0 * x) / length
    dds[2] = (6.0 - 12.0 * x) / (length * length)
    dds[3] = (6.0 * x - 2.0) / length


@njit(cache=True, inline="always")
def _add_band(rows, i, j, value):
    """Accumulate A[i, j] in row-major band storage ``rows[i, BAND + j - i]``."""
    rows[i, BAND + j - i] += value


@njit(cache=True)
def axial_law(stretch, EA, no_compression, strain_measure):
    """Return (a, b): axial force vector n = a r' and b = (da/d lambda) / lambda.

    Engineering strain: tension T = EA (lambda - 1), a = T / lambda.
    Green-Lagrange (thesis III.125): a = EA (lambda^2 - 1) / 2 (second Piola-Kirchhoff).
    """
    if strain_measure == STRAIN_GREEN_LAGRANGE:
        strain = 0.5 * (stretch * stretch - 1.0)
        if no_compression and strain < 0.0:
            return 0.0, 0.0
        return EA * strain, EA
    if no_compression and stretch < 1.0:
        return 0.0, 0.0
    return EA * (1.0 - 1.0 / stretch), EA / (stretch * stretch * stretch)


@njit(cache=True)
def assemble_cable(q, v, acc, cable, seabed, gauss, fluid, c_mass, c_damp, c_stiff, want_jacobian,
                   residual, ab):
    """Residual R = M a + f_int(q, v) - f_ext(q, v, a) and Jacobian
    c_mass dR/da + c_damp dR/dv + c_stiff dR/dq added to ``ab`` in LAPACK band storage
    ``ab[BAND + i - j, j]`` (arguments as :func:`assemble_cable_rows`)."""
    n = q.shape[0]
    rows = np.zeros((n, 2 * BAND + 1))
    assemble_cable_rows(q, v, acc, cable, seabed, gauss, fluid, c_mass, c_damp, c_stiff, want_jacobian,
                        residual, rows)
    if want_jacobian:
        for i in range(n):
            for j in range(max(0, i - BAND), min(n, i + BAND + 1)):
                ab[BAND + i - j, j] += rows[i, BAND + j - i]


@njit(cache=True)
def assemble_cable_rows(q, v, acc, cable, seabed, gauss, fluid, c_mass, c_damp, c_stiff, want_jacobian,
                        residual, rows):
    """Residual R = M a + f_int(q, v) - f_ext(q, v, a) and Jacobian
    c_mass dR/da + c_damp dR/dv + c_stiff dR/dq (row-major band storage
    ``rows[i, BAND + j - i] = A[i, j]``, shape (n, 2 BAND + 1), added to ``rows``).

    q (m and -), v (m/s and 1/s), acc (m/s^2 and 1/s^2): the unknowns and their rates,
    (6 n_nodes,).  cable: ``CableProperties``; seabed: ``SeabedParameters``; gauss:
    ``GaussRule``; fluid: ``FluidKinematicsAtNodes``.  residual (N, overwritten) and rows
    (row band storage, accumulated) are outputs.
    """
    length = cable.element_length
    EA = cable.EA
    EI = cable.EI
    damping = cable.damping
    no_compression = cable.no_compression
    strain_measure = cable.strain_measure
    weight = cable.weight
    mass_per_length = cable.mass_per_length
    point_mass = cable.point_mass
    point_force = cable.point_force
    diameter = cable.diameter
    cd_normal = cable.cd_normal
    cd_tangential = cable.cd_tangential
    ca_normal = cable.ca_normal
    ca_tangential = cable.ca_tangential
    rho_fluid = cable.fluid_density
    mass_damping = cable.mass_damping
    fluid_velocity = fluid.velocity
    fluid_acceleration = fluid.acceleration
    seabed_on = seabed.active
    seabed_point = seabed.point
    seabed_normal = seabed.normal
    seabed_stiffness = seabed.stiffness
    seabed_damping = seabed.damping
    seabed_smoothing = seabed.smoothing
    mu_axial = seabed.friction_axial
    mu_transverse = seabed.friction_transverse
    friction_velocity = seabed.friction_velocity
    gauss_xi = gauss.xi
    gauss_w = gauss.weight
    n_elem = length.shape[0]
    residual[:] = 0.0
    s = np.zeros(4)
    ds = np.zeros(4)
    dds = np.zeros(4)
    rp = np.zeros(3)
    rpp = np.zeros(3)
    vp = np.zeros(3)
    r = np.zeros(3)
    rv = np.zeros(3)
    ra = np.zeros(3)
    dn_dr = np.zeros((3, 3))
    dn_dv = np.zeros((3, 3))
    kc = np.zeros((3, 3))
    dc = np.zeros((3, 3))
    blk = np.zeros((3, 3))
    nvec = np.zeros(3)
    fvec = np.zeros(3)
    ta = np.zeros(3)
    tb = np.zeros(3)
    t = np.zeros(3)
    u = np.zeros(3)
    du = np.zeros(3)
    un = np.zeros(3)
    f_node = np.zeros(3)
    pw = np.zeros(4)
    ng = gauss_xi.shape[0]
    for e in range(n_elem):
        base = 6 * e
        le = length[e]
        for g in range(ng):
            x = gauss_xi[g]
            wq = gauss_w[g] * le
            hermite(x, le, s, ds, dds)
            for c in range(3):
                rp[c] = 0.0
                rpp[c] = 0.0
                vp[c] = 0.0
                r[c] = 0.0
                rv[c] = 0.0
                ra[c] = 0.0
            for k in range(4):
                for c in range(3):
                    idx = base + 3 * k + c
                    rp[c] += ds[k] * q[idx]
                    rpp[c] += dds[k] * q[idx]
                    vp[c] += ds[k] * v[idx]
                    r[c] += s[k] * q[idx]
                    rv[c] += s[k] * v[idx]
                    ra[c] += s[k] * acc[idx]
            # --- consistent structural mass: M a
            mu = mass_per_length[e]
            for k in range(4):
                for c in range(3):
                    residual[base + 3 * k + c] += wq * mu * s[k] * (ra[c] + mass_damping * rv[c])
            # --- axial force (elastic + material damping) and its tangents
            stretch = math.sqrt(rp[0] * rp[0] + rp[1] * rp[1] + rp[2] * rp[2])
            a_el, b_el = axial_law(stretch, EA[e], no_compression[e], strain_measure)
            rate = rp[0] * vp[0] + rp[1] * vp[1] + rp[2] * vp[2]  # = lambda * dlambda/dt
            inv_l2 = 1.0 / (stretch * stretch)
            a_d = damping[e] * rate * inv_l2
            a_tot = a_el + a_d
            for c in range(3):
                nvec[c] = a_tot * rp[c]
            for k in range(4):
                for c in range(3):
                    residual[base + 3 * k + c] += wq * (ds[k] * nvec[c] + EI[e] * dds[k] * rpp[c])
            # --- submerged weight (consistent load)
            for k in range(4):
                residual[base + 3 * k + 2] += wq * s[k] * weight[e]
            # --- seabed contact and friction at the Gauss points
            fn = 0.0
            if seabed_on:
                pen = 0.0
                vn = 0.0
                for c in range(3):
                    pen -= (r[c] - seabed_point[c]) * seabed_normal[c]
                    vn += rv[c] * seabed_normal[c]
                if pen > 0.0:
                    # penalty smoothed over the first seabed_smoothing metres (C1 onset)
                    if pen < seabed_smoothing:
                        gap = 0.5 * pen * pen / seabed_smoothing
                        dgap = pen / seabed_smoothing
                        ramp = dgap
                        dramp = 1.0 / seabed_smoothing
                    else:
                        gap = pen - 0.5 * seabed_smoothing
                        dgap = 1.0
                        ramp = 1.0
                        dramp = 0.0
                    fn = diameter[e] * (seabed_stiffness * gap - seabed_damping * vn * ramp)
                    if fn > 0.0:
                        for c in range(3):
                            fvec[c] = fn * seabed_normal[c]
                        # friction: axial direction = cable tangent projected on the plane
                        tdotn = 0.0
                        for c in range(3):
                            tdotn += rp[c] * seabed_normal[c]
                        for c in range(3):
                            ta[c] = rp[c] - tdotn * seabed_normal[c]
                        tan_norm = math.sqrt(ta[0] ** 2 + ta[1] ** 2 + ta[2] ** 2)
                        for c in range(3):
                            ta[c] /= tan_norm
                        tb[0] = seabed_normal[1] * ta[2] - seabed_normal[2] * ta[1]
                        tb[1] = seabed_normal[2] * ta[0] - seabed_normal[0] * ta[2]
                        tb[2] = seabed_normal[0] * ta[1] - seabed_normal[1] * ta[0]
                        va = rv[0] * ta[0] + rv[1] * ta[1] + rv[2] * ta[2]
                        vb = rv[0] * tb[0] + rv[1] * tb[1] + rv[2] * tb[2]
                        sa, lin_a = _saturate(va / friction_velocity)
                        sb, lin_b = _saturate(vb / friction_velocity)
                        for c in range(3):
                            fvec[c] -= fn * (mu_axial * sa * ta[c] + mu_transverse * sb * tb[c])
                        for k in range(4):
                            for c in range(3):
                                residual[base + 3 * k + c] -= wq * s[k] * fvec[c]
                        if want_jacobian:
                            kn = diameter[e] * (seabed_stiffness * dgap - seabed_damping * vn * dramp)
                            cn = diameter[e] * seabed_damping * ramp
                            for c in range(3):
                                for d in range(3):
                                    nn = seabed_normal[c] * seabed_normal[d]
                                    fr = mu_axial * sa * ta[c] + mu_transverse * sb * tb[c]
                                    # dF/dr = -kn n n^T (normal), friction scales with fn
                                    kc[c, d] = kn * nn - fr * kn * seabed_normal[d]
                                    dc[c, d] = cn * nn - fr * cn * seabed_normal[d] + fn / friction_velocity * (
                                        mu_axial * lin_a * ta[c] * ta[d] + mu_transverse * lin_b * tb[c] * tb[d])
                            for c in range(3):
                                for d in range(3):
                                    blk[c, d] = c_stiff * kc[c, d] + c_damp * dc[c, d]
                            for k in range(4):
                                for m in range(4):
                                    fac = wq * s[k] * s[m]
                                    for c in range(3):
                                        for d in range(3):
                                            _add_band(rows, base + 3 * k + c, base + 3 * m + d, fac * blk[c, d])
            if want_jacobian:
                # mass
                for k in range(4):
                    for m in range(4):
                        fac = (c_mass + c_damp * mass_damping) * wq * mu * s[k] * s[m]
                        for c in range(3):
                            _add_band(rows, base + 3 * k + c, base + 3 * m + c, fac)
                # axial tangents: dn/dr' and dn/dv'
                for c in range(3):
                    for d in range(3):
                        dn_dr[c, d] = b_el * rp[c] * rp[d] + rp[c] * damping[e] * inv_l2 * (
                            vp[d] - 2.0 * rate * inv_l2 * rp[d])
                        dn_dv[c, d] = damping[e] * inv_l2 * rp[c] * rp[d]
                    dn_dr[c, c] += a_tot
                for c in range(3):
                    for d in range(3):
                        blk[c, d] = c_stiff * dn_dr[c, d] + c_damp * dn_dv[c, d]
                for k in range(4):
                    for m in range(4):
                        fac = wq * ds[k] * ds[m]
                        fb = wq * EI[e] * dds[k] * dds[m]
                        for c in range(3):
                            for d in range(3):
                                val = fac * blk[c, d]
                                if c == d:
                                    val += c_stiff * fb
                                _add_band(rows, base + 3 * k + c, base + 3 * m + d, val)
        # --- Morison loads: nodal values, distributed linearly along the element (IV.73-74)
        if rho_fluid > 0.0:
            area = 0.25 * math.pi * diameter[e] ** 2
            for j in range(2):
                node = e + j
                nb = 6 * node
                tx = q[nb + 3]
                ty = q[nb + 4]
                tz = q[nb + 5]
                tn = math.sqrt(tx * tx + ty * ty + tz * tz)
                t[0] = tx / tn
                t[1] = ty / tn
                t[2] = tz / tn
                for c in range(3):
                    u[c] = fluid_velocity[node, c] - v[nb + c]
                    du[c] = fluid_acceleration[node, c] - acc[nb + c]
                ut_s = u[0] * t[0] + u[1] * t[1] + u[2] * t[2]
                for c in range(3):
                    un[c] = u[c] - ut_s * t[c]
                un_mag = math.sqrt(un[0] ** 2 + un[1] ** 2 + un[2] ** 2)
                cn_ = 0.5 * rho_fluid * cd_normal[e] * diameter[e]
                ct_ = 0.5 * rho_fluid * cd_tangential[e] * math.pi * diameter[e]
                dut_s = du[0] * t[0] + du[1] * t[1] + du[2] * t[2]
                for c in range(3):
                    f_node[c] = (cn_ * un_mag * un[c] + ct_ * abs(ut_s) * ut_s * t[c]
                                 + rho_fluid * area * (ca_normal[e] * (du[c] - dut_s * t[c])
                                                       + ca_tangential[e] * dut_s * t[c]
                                                       + fluid_acceleration[node, c]))
                # exact weights P[k] = int_0^l s_k phi_j ds, phi_0 = 1 - s/l, phi_1 = s/l
                if j == 0:
                    pw[0] = 0.35 * le
                    pw[1] = le * le / 20.0
                    pw[2] = 0.15 * le
                    pw[3] = -le * le / 30.0
                else:
                    pw[0] = 0.15 * le
                    pw[1] = le * le / 30.0
                    pw[2] = 0.35 * le
                    pw[3] = -le * le / 20.0
                for k in range(4):
                    for c in range(3):
                        residual[base + 3 * k + c] -= pw[k] * f_node[c]
                if want_jacobian:
                    # dR/dv_node = + df/du ; dR/da_node = + rho A (Can Pn + Cat t t^T)
                    for c in range(3):
                        for d in range(3):
                            pn = (1.0 if c == d else 0.0) - t[c] * t[d]
                            dfdu = 2.0 * ct_ * abs(ut_s) * t[c] * t[d] + cn_ * un_mag * pn
                            if un_mag > 0.0:
                                dfdu += cn_ * un[c] * un[d] / un_mag
                            dc[c, d] = dfdu
                            kc[c, d] = rho_fluid * area * (ca_normal[e] * pn + ca_tangential[e] * t[c] * t[d])
                    for k in range(4):
                        fac = pw[k]
                        for c in range(3):
                            for d in range(3):
                                _add_band(rows, base + 3 * k + c, nb + d,
                                          fac * (c_damp * dc[c, d] + c_mass * kc[c, d]))
                    # dependence on the nodal slope through t = r'/|r'|: df/dt (I - t t^T)/|r'|
                    if c_stiff != 0.0:
                        for c in range(3):
                            for d in range(3):
                                delta = 1.0 if c == d else 0.0
                                # normal drag: d(|un| un)/dun . dun/dt, dun/dt = -(t u^T + (u.t) I)
                                val = 0.0
                                for m in range(3):
                                    g = cn_ * un_mag * (1.0 if c == m else 0.0)
                                    if un_mag > 0.0:
                                        g += cn_ * un[c] * un[m] / un_mag
                                    val -= g * (t[m] * u[d] + (ut_s if m == d else 0.0))
                                # tangential drag |u.t| (u.t) t
                                val += ct_ * (2.0 * abs(ut_s) * t[c] * u[d] + abs(ut_s) * ut_s * delta)
                                # added mass (C_at - C_an) (du.t) t
                                val += rho_fluid * area * (ca_tangential[e] - ca_normal[e]) * (
                                    t[c] * du[d] + dut_s * delta)
                                kc[c, d] = val
                        for c in range(3):
                            for d in range(3):
                                dc[c, d] = 0.0
                                for m in range(3):
                                    dc[c, d] += kc[c, m] * ((1.0 if m == d else 0.0) - t[m] * t[d]) / tn
                        for k in range(4):
                            fac = -pw[k] * c_stiff
                            for c in range(3):
                                for d in range(3):
                                    _add_band(rows, base + 3 * k + c, nb + 3 + d, fac * dc[c, d])
    # --- point masses / buoys at nodes
    n_nodes = n_elem + 1
    for node in range(n_nodes):
        nb = 6 * node
        for c in range(3):
            residual[nb + c] += point_mass[node] * acc[nb + c] - point_force[node, c]
            if want_jacobian:
                _add_band(rows, nb + c, nb + c, c_mass * point_mass[node])


@njit(cache=True)
def node_tension(q, cable):
    """Tension (N) at every node from its slope (stretch = |r'|); interior nodes take the
    mean of the two adjacent elements' laws (they differ only at segment junctions).
    cable: ``CableProperties``."""
    EA = cable.EA
    no_compression = cable.no_compression
    strain_measure = cable.strain_measure
    n_elem = cable.element_length.shape[0]
    out = np.zeros(n_elem + 1)
    count = np.zeros(n_elem + 1)
    for e in range(n_elem):
        for j in range(2):
            nb = 6 * (e + j)
            lam = math.sqrt(q[nb + 3] ** 2 + q[nb + 4] ** 2 + q[nb + 5] ** 2)
            a, b = axial_law(lam, EA[e], no_compression[e], strain_measure)
            out[e + j] += a * lam
            count[e + j] += 1.0
    return out / count


@njit(cache=True)
def cable_energy(q, v, cable, gauss):
    """Kinetic energy, elastic strain energy and potential of the weights (J).
    cable: ``CableProperties``; gauss: ``GaussRule``."""
    length = cable.element_length
    EA = cable.EA
    EI = cable.EI
    strain_measure = cable.strain_measure
    no_compression = cable.no_compression
    weight = cable.weight
    mass_per_length = cable.mass_per_length
    point_mass = cable.point_mass
    point_force = cable.point_force
    gauss_xi = gauss.xi
    gauss_w = gauss.weight
    n_elem = length.shape[0]
    s = np.zeros(4)
    ds = np.zeros(4)
    dds = np.zeros(4)
    kinetic = 0.0
    elastic = 0.0
    potential = 0.0
    for e in range(n_elem):
        base = 6 * e
        le = length[e]
        for g in range(gauss_xi.shape[0]):
            hermite(gauss_xi[g], le, s, ds, dds)
            wq = gauss_w[g] * le
            rp = np.zeros(3)
            rpp = np.zeros(3)
            rv = np.zeros(3)
            z = 0.0
            for k in range(4):
                for c in range(3):
                    rp[c] += ds[k] * q[base + 3 * k + c]
                    rpp[c] += dds[k] * q[base + 3 * k + c]
                    rv[c] += s[k] * v[base + 3 * k + c]
                z += s[k] * q[base + 3 * k + 2]
            lam = math.sqrt(rp[0] ** 2 + rp[1] ** 2 + rp[2] ** 2)
            if strain_measure == STRAIN_GREEN_LAGRANGE:
                eps = 0.5 * (lam * lam - 1.0)
            else:
                eps = lam - 1.0
            if not (no_compression[e] and eps < 0.0):
                elastic += wq * 0.5 * EA[e] * eps * eps
            elastic += wq * 0.5 * EI[e] * (rpp[0] ** 2 + rpp[1] ** 2 + rpp[2] ** 2)
            kinetic += wq * 0.5 * mass_per_length[e] * (rv[0] ** 2 + rv[1] ** 2 + rv[2] ** 2)
            potential += wq * weight[e] * z
    for node in range(n_elem + 1):
        nb = 6 * node
        kinetic += 0.5 * point_mass[node] * (v[nb] ** 2 + v[nb + 1] ** 2 + v[nb + 2] ** 2)
        for c in range(3):
            potential -= point_force[node, c] * q[nb + c]
    return kinetic, elastic, potential


@njit(cache=True)
def evaluate_points(q, length, element, xi_bar):
    """Positions (m) on the cable at local coordinates xi_bar of the given elements."""
    out = np.zeros((element.shape[0], 3))
    s = np.zeros(4)
    ds = np.zeros(4)
    dds = np.zeros(4)
    for p in range(element.shape[0]):
        e = element[p]
        hermite(xi_bar[p], length[e], s, ds, dds)
        for k in range(4):
            for c in range(3):
                out[p, c] += s[k] * q[6 * e + 3 * k + c]
    return out


@njit(cache=True)
def eliminate(ab, rhs, dofs):
    """Replace rows and columns ``dofs`` of a band matrix (LAPACK storage) by the
    identity, rhs by 0."""
    n = ab.shape[1]
    for i in dofs:
        for r in range(ab.shape[0]):
            ab[r, i] = 0.0
        lo = max(0, i - BAND)
        hi = min(n, i + BAND + 1)
        for j in range(lo, hi):
            ab[BAND + i - j, j] = 0.0
        ab[BAND, i] = 1.0
        rhs[i] = 0.0


@njit(cache=True)
def eliminate_rows(rows, rhs, dofs):
    """:func:`eliminate` for row-major band storage ``rows[i, BAND + j - i]``."""
    n = rows.shape[0]
    for i in dofs:
        for c in range(rows.shape[1]):
            rows[i, c] = 0.0
        lo = max(0, i - BAND)
        hi = min(n, i + BAND + 1)
        for r in range(lo, hi):
            rows[r, BAND + i - r] = 0.0
        rows[i, BAND] = 1.0
        rhs[i] = 0.0


@njit(cache=True)
def band_lu_solve(ab, rhs):
    """Solve A x = rhs in place for A in band storage (half-width BAND), LU without
    pivoting (the generalised-alpha matrix M + gamma' D + beta' K is mass-dominated).
    Returns False when a pivot vanishes."""
    n = ab.shape[1]
    scale = 0.0
    for j in range(n):
        scale = max(scale, abs(ab[BAND, j]))
    for k in range(n):
        pivot = ab[BAND, k]
        if abs(pivot) <= 1e-13 * scale:
            return False
        hi = min(n - 1, k + BAND)
        for i in range(k + 1, hi + 1):
            factor = ab[BAND + i - k, k] / pivot
            if factor == 0.0:
                continue
            ab[BAND + i - k, k] = factor
            for j in range(k + 1, hi + 1):
                ab[BAND + i - j, j] -= factor * ab[BAND + k - j, j]
            rhs[i] -= factor * rhs[k]
    for k in range(n - 1, -1, -1):
        acc = rhs[k]
        hi = min(n - 1, k + BAND)
        for j in range(k + 1, hi + 1):
            acc -= ab[BAND + k - j, j] * rhs[j]
        rhs[k] = acc / ab[BAND, k]
    return True


@njit(cache=True)
def band_rows_lu_solve(rows, rhs):
    """:func:`band_lu_solve` for row-major band storage ``rows[i, BAND + j - i]`` (the
    same operations in the same order, so the same result to the last bit; the rows are
    contiguous, which the compiler vectorises).  Returns False when a pivot vanishes."""
    n = rows.shape[0]
    scale = 0.0
    for j in range(n):
        scale = max(scale, abs(rows[j, BAND]))
    for k in range(n):
        pivot = rows[k, BAND]
        if abs(pivot) <= 1e-13 * scale:
            return False
        hi = min(n - 1, k + BAND)
        for i in range(k + 1, hi + 1):
            factor = rows[i, BAND + k - i] / pivot
            if factor == 0.0:
                continue
            rows[i, BAND + k - i] = factor
            off_i = BAND - i
            off_k = BAND - k
            for j in range(k + 1, hi + 1):
                rows[i, off_i + j] -= factor * rows[k, off_k + j]
            rhs[i] -= factor * rhs[k]
    for k in range(n - 1, -1, -1):
        acc = rhs[k]
        hi = min(n - 1, k + BAND)
        for j in range(k + 1, hi + 1):
            acc -= rows[k, BAND + j - k] * rhs[j]
        rhs[k] = acc / rows[k, BAND]
    return True


@njit(cache=True)
def slopes_flipped(q_old, q_new):
    """True if any nodal slope turned by more than 90 degrees between q_old and q_new."""
    for node in range(q_old.shape[0] // 6):
        b = 6 * node + 3
        if q_old[b] * q_new[b] + q_old[b + 1] * q_new[b + 1] + q_old[b + 2] * q_new[b + 2] <= 0.0:
            return True
    return False


@njit(cache=True)
def generalized_alpha_newton(q_base, v_base, acc_guess, acc_old, a_old, alpha_m, alpha_f, beta, gamma, h,
                             fixed, free_mask, prescribed_q, prescribed_v, tol, max_iterations,
                             cable, seabed, gauss, fluid):
    """Newton iteration of one generalised-alpha step on the accelerations (see
    ``moorfsi.mooring.dynamics``).  Returns (status, q, v, acc, a_new, residual, iterations)
    with status 0 converged, 1 not converged / NaN, 2 zero pivot.  cable:
    ``CableProperties``, seabed: ``SeabedParameters``, gauss: ``GaussRule``, fluid:
    ``FluidKinematicsAtNodes`` (held for the whole step)."""
    n = q_base.shape[0]
    scale = (1 - alpha_f) / (1 - alpha_m)
    beta_p = h * h * beta * scale
    gamma_p = h * gamma * scale
    acc = acc_guess.copy()
    residual = np.zeros(n)
    rows = np.zeros((n, 2 * BAND + 1))
    rhs = np.zeros(n)
    q = np.zeros(n)
    v = np.zeros(n)
    a_new = np.zeros(n)
    previous_norm = np.inf
    previous_acc = acc.copy()
    direction = np.zeros(n)
    relax = 1.0
    for it in range(max_iterations):
        for i in range(n):
            a_new[i] = ((1 - alpha_f) * acc[i] + alpha_f * acc_old[i] - alpha_m * a_old[i]) / (1 - alpha_m)
            q[i] = q_base[i] + h * h * beta * a_new[i]
            v[i] = v_base[i] + h * gamma * a_new[i]
        for k in range(fixed.shape[0]):
            q[fixed[k]] = prescribed_q[k]
            v[fixed[k]] = prescribed_v[k]
        rows[:, :] = 0.0
        assemble_cable_rows(q, v, acc, cable, seabed, gauss, fluid, 1.0, gamma_p, beta_p, True, residual, rows)
        norm = 0.0
        for i in range(n):
            if free_mask[i]:
                x = abs(residual[i])
                if not (x <= 1e300):  # NaN or inf
                    return 1, q, v, acc, a_new, residual, it
                if x > norm:
                    norm = x
        if norm < tol:
            return 0, q, v, acc, a_new, residual, it
        if norm > previous_norm and relax > 1.0 / 16:
            relax *= 0.5
            for i in range(n):
                acc[i] = previous_acc[i] + relax * direction[i]
            continue
        for i in range(n):
            rhs[i] = -residual[i]
        eliminate_rows(rows, rhs, fixed)
        if not band_rows_lu_solve(rows, rhs):
            return 2, q, v, acc, a_new, residual, it
        previous_norm = norm
        relax = 1.0
        for i in range(n):
            previous_acc[i] = acc[i]
            direction[i] = rhs[i]
            acc[i] += rhs[i]
    return 1, q, v, acc, a_new, residual, max_iterations
