"""``cohesion bond`` — Potyondy & Cundall (2004) parallel bond, as LIGGGHTS-INL's
cohesion_model_bond computes it (docs/spec.md §7). Pair contacts only (walls hold no bonds).

Creation: with zero load, between centres closer than d_c = ``createDistanceBond``, in the step
numbered ``tsCreateBond`` (``create`` is true then; with ``createBondAlways on`` in every
step); only for type pairs with λ = ``radiusMultiplierBond`` > 0. L_0 = the centre distance then.

Beam: r_b = λ·min(r_i, r_j), A = π r_b², I = π r_b⁴/4, J = π r_b⁴/2; k_n^b, k_t^b =
``normalBondStiffnessPerUnitArea``, ``tangentialBondStiffnessPerUnitArea``. With n from j to i,
L the centre distance, the bond's centre splitting L in the ratio of the radii (lever arms
c_i = L r_i/(r_i + r_j), c_j = L r_j/(r_i + r_j)) and

    v_t = tangential part of  v_i − v_j − (c_i ω_i + c_j ω_j) × n   (velocity at the bond centre)
    ω_n, ω_t = normal and tangential parts of  ω_i − ω_j,

the loads on i are (−them on j, the shear force's moment −c n × F_t on both):

    F_n = k_n^b A (L_0 − L)            explicit (positive = compression, pushes i along +n)
    F_t ← P_t(F_t) − k_t^b A v_t Δt    shear force, incremental
    T_n ← P_n(T_n) − k_t^b J ω_n Δt    twisting moment
    T_t ← P_t(T_t) − k_n^b I ω_t Δt    bending moment

P_t, P_n project the stored vector onto the current tangent plane or normal line first (the
pair rotated: "the vectors rotate with the pair"; LIGGGHTS-INL projects T_t onto ω_t instead,
which drops a bending moment whenever the bending direction turns — we keep it). The switches
``tensionStress``, ``compressionStress``, ``shearStress``, ``normalTorqueStress``,
``shearTorqueStress`` (default on) say which of these the bond carries, as in LIGGGHTS-INL.

Breakage (only when the history is updated): the centre distance exceeds ``B_DMAX``
(``maxDistanceBond``; see ``table.py`` for stressBreak), or with ``stressBreak on``
σ = |F_n|/A + |T_t| r_b/I > ``maxSigmaBond`` or τ = |F_t|/A + |T_n| r_b/J > ``maxTauBond``,
evaluated on the undamped loads of this step. A broken bond exerts nothing in that step, its
columns are cleared, and it never heals unless it is created again. If the spheres touch when it
breaks, ``SUPPRESS`` is set: with ``disableNormalWhenBonded on`` the normal model stays off until
that contact has ended (the spheres separated beyond the normal model's range), so a pair does
not spring apart on the overlap the bond held.

Damping (``dampingBond on``): each Cartesian component of each load is reduced by α·|F_k|
against the sign of the matching velocity component (local non-viscous damping; α from
``damping{Normal,Tangential}{Force,Torque}Bond``, 0 with dampingBond off); the history keeps the
undamped values.

Returns (acting, F on i (3), τ_i (3), τ_j (3)) and updates the bond columns of ``h`` when
``update``.
"""
import math

from numba import njit

from ..coefficients import (B_COMPRESSION, B_CREATE, B_DAMP_FN, B_DAMP_FT, B_DAMP_TN, B_DAMP_TT,
                            B_DMAX, B_KN, B_KT, B_LAMBDA, B_NTORQUE, B_SHEAR, B_SIGMA, B_STRESS,
                            B_TAU, B_TENSION, B_TTORQUE)
from ..history import (ACTIVE, BFT0, BFT1, BFT2, BOND as BOND_COL, BOND_L0, BTN0, BTN1, BTN2,
                       BTT0, BTT1, BTT2, HIST_LEN, SUPPRESS)
from .. import fills
from ..declare import Keyword, Property, SubModel
from ..result import Contact, no_contact
from ._nobond import BEYOND, near, surface_force  # noqa: F401

COHESION = False
BOND = True


@njit(cache=True, inline="always")
def force(delta, r, ri, rj, R, c, h, update):
    return 0.0


@njit(cache=True, inline="always")
def _damped(f, alpha, v):
    """f − α|f|·sign(v), sign(0) = 0 (a load at rest is not damped)."""
    if v > 0.0:
        return f - alpha * abs(f)
    if v < 0.0:
        return f + alpha * abs(f)
    return f


@njit(cache=True, inline="always")
def _break(h, touching):
    for col in range(BOND_COL, HIST_LEN):
        h[col] = 0.0
    if touching:
        h[SUPPRESS] = 1.0


# compiled once for every model combination with bonds and called, not inlined into the pair
# kernel: inlined, its branches doubled the kernel's first compile (13.5 s for jkr + bond)
@njit(cache=True, error_model="numpy")
def bond(dx0, dx1, dx2, rsq, ri, rj, vi0, vi1, vi2, vj0, vj1, vj2, wi0, wi1, wi2, wj0, wj1, wj2,
         h, c, dt, update, create):
    r = math.sqrt(rsq)
    if h[BOND_COL] == 0.0:
        if not (update and create and c[B_LAMBDA] > 0.0 and r < c[B_CREATE]):
            return no_contact()
        for col in range(BOND_COL, HIST_LEN):
            h[col] = 0.0
        h[BOND_COL] = 1.0
        h[BOND_L0] = r
    radsum = ri + rj
    if update and r > c[B_DMAX]:
        _break(h, h[ACTIVE] != 0.0 or r < radsum)
        return no_contact()
    # two centres at one point (an input mistake, warned at set-up): no normal, no force,
    # instead of a division by zero inside a parallel loop
    rinv = 1.0 / max(r, 1e-300)
    n0, n1, n2 = dx0 * rinv, dx1 * rinv, dx2 * rinv
    rb = c[B_LAMBDA] * min(ri, rj)
    rb2 = rb * rb
    area = math.pi * rb2
    inertia = 0.25 * math.pi * rb2 * rb2      # I = π r_b⁴/4
    polar = 2.0 * inertia                     # J = π r_b⁴/2
    kn = c[B_KN]
    kt = c[B_KT]
    ci = r * ri / radsum
    cj = r * rj / radsum
    # relative velocity at the bond centre, and relative spin
    w0 = ci * wi0 + cj * wj0
    w1 = ci * wi1 + cj * wj1
    w2 = ci * wi2 + cj * wj2
    vc0 = vi0 - vj0 - (w1 * n2 - w2 * n1)
    vc1 = vi1 - vj1 - (w2 * n0 - w0 * n2)
    vc2 = vi2 - vj2 - (w0 * n1 - w1 * n0)
    vn = vc0 * n0 + vc1 * n1 + vc2 * n2
    vt0, vt1, vt2 = vc0 - vn * n0, vc1 - vn * n1, vc2 - vn * n2
    o0, o1, o2 = wi0 - wj0, wi1 - wj1, wi2 - wj2
    on = o0 * n0 + o1 * n1 + o2 * n2
    on0, on1, on2 = on * n0, on * n1, on * n2
    ot0, ot1, ot2 = o0 - on0, o1 - on1, o2 - on2

    # normal force, explicit in the stretch
    disp = h[BOND_L0] - r
    fn = 0.0
    if (c[B_TENSION] != 0.0 and disp < 0.0) or (c[B_COMPRESSION] != 0.0 and disp > 0.0):
        fn = kn * area * disp
    # shear force: stored vector turned into the tangent plane, then the increment
    ft0 = ft1 = ft2 = 0.0
    if c[B_SHEAR] != 0.0:
        ft0, ft1, ft2 = h[BFT0], h[BFT1], h[BFT2]
        p = ft0 * n0 + ft1 * n1 + ft2 * n2
        ft0, ft1, ft2 = ft0 - p * n0, ft1 - p * n1, ft2 - p * n2
        if update:
            s = kt * area * dt
            ft0, ft1, ft2 = ft0 - s * vt0, ft1 - s * vt1, ft2 - s * vt2
    # twisting moment: stored vector onto the normal line, then the increment
    tn0 = tn1 = tn2 = 0.0
    if c[B_NTORQUE] != 0.0:
        p = h[BTN0] * n0 + h[BTN1] * n1 + h[BTN2] * n2
        tn0, tn1, tn2 = p * n0, p * n1, p * n2
        if update:
            s = kt * polar * dt
            tn0, tn1, tn2 = tn0 - s * on0, tn1 - s * on1, tn2 - s * on2
    # bending moment: stored vector into the tangent plane, then the increment
    tt0 = tt1 = tt2 = 0.0
    if c[B_TTORQUE] != 0.0:
        tt0, tt1, tt2 = h[BTT0], h[BTT1], h[BTT2]
        p = tt0 * n0 + tt1 * n1 + tt2 * n2
        tt0, tt1, tt2 = tt0 - p * n0, tt1 - p * n1, tt2 - p * n2
        if update:
            s = kn * inertia * dt
            tt0, tt1, tt2 = tt0 - s * ot0, tt1 - s * ot1, tt2 - s * ot2

    if update and c[B_STRESS] != 0.0:
        ft = math.sqrt(ft0 * ft0 + ft1 * ft1 + ft2 * ft2)
        tn = math.sqrt(tn0 * tn0 + tn1 * tn1 + tn2 * tn2)
        tt = math.sqrt(tt0 * tt0 + tt1 * tt1 + tt2 * tt2)
        sigma = abs(fn) / area + tt * rb / inertia
        tau = ft / area + tn * rb / polar
        if sigma > c[B_SIGMA] or tau > c[B_TAU]:
            _break(h, h[ACTIVE] != 0.0 or r < radsum)
            return no_contact()
    if update:
        h[BFT0], h[BFT1], h[BFT2] = ft0, ft1, ft2
        h[BTN0], h[BTN1], h[BTN2] = tn0, tn1, tn2
        h[BTT0], h[BTT1], h[BTT2] = tt0, tt1, tt2

    # damping against each velocity component (α = 0 with dampingBond off)
    a = c[B_DAMP_FN]
    fx = _damped(fn * n0, a, vn * n0)
    fy = _damped(fn * n1, a, vn * n1)
    fz = _damped(fn * n2, a, vn * n2)
    a = c[B_DAMP_FT]
    ft0, ft1, ft2 = _damped(ft0, a, vt0), _damped(ft1, a, vt1), _damped(ft2, a, vt2)
    a = c[B_DAMP_TN]
    tn0, tn1, tn2 = _damped(tn0, a, on0), _damped(tn1, a, on1), _damped(tn2, a, on2)
    a = c[B_DAMP_TT]
    tt0, tt1, tt2 = _damped(tt0, a, ot0), _damped(tt1, a, ot1), _damped(tt2, a, ot2)

    # moment of the shear force about each centre: −c n × F_t
    cx = n1 * ft2 - n2 * ft1
    cy = n2 * ft0 - n0 * ft2
    cz = n0 * ft1 - n1 * ft0
    mx, my, mz = tn0 + tt0, tn1 + tt1, tn2 + tt2
    return Contact(True, fx + ft0, fy + ft1, fz + ft2,
                   -ci * cx + mx, -ci * cy + my, -ci * cz + mz,
                   -cj * cx - mx, -cj * cy - my, -cj * cz - mz)


def _reach(c, r_star, touch):
    """The larger of the creation and the break distance less the touching distance."""
    if c[B_LAMBDA] <= 0.0:
        return 0.0
    return max(c[B_CREATE], c[B_DMAX]) - touch


def _summary(c, R, wall):
    if wall or c[B_LAMBDA] <= 0.0:
        return ""
    return (f"; bond: r_b = {c[B_LAMBDA]:.4g} x min radius, forms below centre distance "
            f"{c[B_CREATE]:.6g}, breaks beyond {c[B_DMAX]:.6g}"
            + (f" or at sigma > {c[B_SIGMA]:.6g}, tau > {c[B_TAU]:.6g}" if c[B_STRESS] else ""))


def _requires(model):
    who = fills.bond_needed_by(model)
    return [(name, who) for name in fills.bond_properties(model)]


_ON_OFF = ("off", "on")
_PAIR = "peratomtypepair"
DECLARATION = SubModel(
    "cohesion", "bond", __name__,
    keywords=tuple(Keyword(k, _ON_OFF, d, f) for k, d, f in (
        ("stressBreak", "off", "stress_break"), ("createBondAlways", "off", "create_bond_always"),
        ("dampingBond", "on", "damping_bond"), ("tensionStress", "on", "tension_stress"),
        ("compressionStress", "on", "compression_stress"), ("shearStress", "on", "shear_stress"),
        ("normalTorqueStress", "on", "normal_torque_stress"),
        ("shearTorqueStress", "on", "shear_torque_stress"))),
    # which of these are needed depends on the settings (``_requires``)
    properties=tuple(Property(n, _PAIR, 0.0, True, required=False) for n in (
        "radiusMultiplierBond", "normalBondStiffnessPerUnitArea",
        "tangentialBondStiffnessPerUnitArea", "createDistanceBond"))
    + tuple(Property(n, _PAIR, 0.0, False, required=False)
            for n in ("maxDistanceBond", "maxSigmaBond", "maxTauBond"))
    + (Property("tsCreateBond", "scalar", 0.0, True, required=False),)
    # LIGGGHTS-INL: a damping fraction of the load, 0 to 1
    + tuple(Property(n, _PAIR, 0.0, True, 1.0, True, required=False)
            for n in fills.BOND_DAMPING_PROPERTIES),
    history=("BOND_COL", "BOND_L0", "BFT0", "BFT1", "BFT2", "BTN0", "BTN1", "BTN2", "BTT0", "BTT1",
             "BTT2"),
    writes=("SUPPRESS",), requires=_requires, reach=_reach, walls=False, fill=fills.bond,
    summary=_summary,
    coarse_graining=False)
