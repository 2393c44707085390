#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Golden contact forces for tests/physics/test_golden_forces.cpp, in the style of LAMMPS's
force-style tests: a list of contact states per model and the force, torques and updated
history that design/physics.md prescribes for them.

The expected values are computed here, independently of the C++ plugins, from the formulas of
physics.md in 50-digit arithmetic (mpmath), and rounded to doubles only when written. Every
input is first rounded to the double the C++ reads from the YAML, so both sides start from the
same numbers. The JKR contact radius is found by bisection (not by the plugin's iteration).

Run by hand after changing a case or the physics; the output is committed and CI does not run
this script:
    python3 tests/physics/golden/generate_golden.py
writes hertz_mindlin.yaml and jkr.yaml beside this file.
"""
import math
import pathlib

from mpmath import mp, mpf, sqrt, log, pi, cbrt, fabs

mp.dps = 50
HERE = pathlib.Path(__file__).resolve().parent
# Compared per component as |got - expected| <= TOLERANCE * scale, where each case's scale is
# the sum of the magnitudes of the terms that make up the quantity, so that cancellation (for
# example near JKR's zero-force overlap) is judged against the size of the terms.
TOLERANCE = 1e-12

SOIL = {"density": 2610.0, "shear_modulus": 1.15e7, "poisson_ratio": 0.41}  # seed material
STEEL = {"density": 7800.0, "shear_modulus": 7.9e10, "poisson_ratio": 0.3}
CLAY = {"density": 2000.0, "shear_modulus": 5.0e6, "poisson_ratio": 0.35}


def d(x):
    """The double the C++ side sees, as a 50-digit number."""
    return mpf(float(x))


def vec(v):
    return [d(x) for x in v]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def norm(a):
    return sqrt(dot(a, a))


def unit(v):
    """A unit vector rounded to doubles (both sides use these doubles as the normal)."""
    length = math.sqrt(sum(x * x for x in v))
    return [x / length for x in v]


def sphere_mass(material, radius):
    return float(d(material["density"]) * 4 * pi / 3 * d(radius) ** 3)


def effective_properties(case):
    mi, mj = case["material_i"], case["material_j"]
    e_i = 2 * d(mi["shear_modulus"]) * (1 + d(mi["poisson_ratio"]))
    e_j = 2 * d(mj["shear_modulus"]) * (1 + d(mj["poisson_ratio"]))
    youngs = 1 / ((1 - d(mi["poisson_ratio"]) ** 2) / e_i + (1 - d(mj["poisson_ratio"]) ** 2) / e_j)
    shear = 1 / ((2 - d(mi["poisson_ratio"])) / d(mi["shear_modulus"]) + (2 - d(mj["poisson_ratio"])) / d(mj["shear_modulus"]))
    ri, rj = d(case["radius_i"]), d(case["radius_j"])
    mass_i, mass_j = d(case["mass_i"]), d(case["mass_j"])
    radius = ri * rj / (ri + rj) if rj > 0 else ri  # a wall has radius_j = 0
    mass = mass_i * mass_j / (mass_i + mass_j) if mass_j > 0 else mass_i
    e = d(case["parameters"]["restitution"])
    beta = log(e) / sqrt(log(e) ** 2 + pi**2)
    return youngs, shear, radius, mass, beta


def tangential(n, v_t, dt, stiffness, damping, limit, history):
    """physics.md: rotate delta_t into the tangent plane keeping its length, integrate, and on
    sliding truncate the spring so its elastic part equals the Coulomb limit."""
    delta = list(history[:3])
    old = norm(delta)
    along = dot(delta, n)
    delta = [x - along * nk for x, nk in zip(delta, n)]
    new = norm(delta)
    if new > 0 and old > 0:
        delta = [x * old / new for x in delta]
    delta = [x + vt * dt for x, vt in zip(delta, v_t)]
    force = [-stiffness * x + damping * vt for x, vt in zip(delta, v_t)]
    size = norm(force)
    slipping = size > limit
    if slipping:
        force = [f * limit / size for f in force]
        delta = [-f / stiffness for f in force]
    return force, delta, slipping, stiffness * norm(delta) + fabs(damping) * norm(v_t)


def rolling(mu_r, load, radius, omega):
    size = norm(omega)
    if size == 0 or mu_r == 0:
        return [mpf(0)] * 3
    return [-mu_r * load * radius * w / size for w in omega]


def contact_inputs(case):
    n = vec(case["normal"])
    v = vec(case["relative_velocity"])
    v_n = dot(v, n)
    v_t = [x - v_n * nk for x, nk in zip(v, n)]
    return n, v, v_n, v_t


def hertz_mindlin(case):
    youngs, shear, radius, mass, beta = effective_properties(case)
    p = case["parameters"]
    mu, mu_r = d(p["friction"]), d(p.get("rolling_friction", 0.0))
    delta = d(case["overlap"])
    history = vec(case["history"])
    zero = [mpf(0)] * 3
    if delta <= 0:
        scale = 4 * youngs / 3 * sqrt(radius) * fabs(delta) ** mpf(1.5) + mpf("1e-30")
        return zero, zero, zero, [mpf(0)] * 3, scale, scale * d(case["radius_i"]), [1e-30] * 3, "no contact"
    n, v, v_n, v_t = contact_inputs(case)
    root = sqrt(radius * delta)
    s_n, s_t = 2 * youngs * root, 8 * shear * root
    f_elastic = 4 * youngs / 3 * sqrt(radius) * delta ** mpf(1.5)
    f_damping = 2 * sqrt(mpf(5) / 6) * beta * sqrt(s_n * mass) * v_n
    f_t, delta_t, slipping, t_scale = tangential(n, v_t, d(case["time_step"]), s_t,
                                                 2 * sqrt(mpf(5) / 6) * beta * sqrt(s_t * mass), mu * f_elastic, history)
    force = [(f_elastic + f_damping) * nk + ft for nk, ft in zip(n, f_t)]
    tau_i = rolling(mu_r, f_elastic, d(case["radius_i"]), vec(case["angular_velocity_i"]))
    tau_j = rolling(mu_r, f_elastic, d(case["radius_j"]), vec(case["angular_velocity_j"])) if case["radius_j"] > 0 else zero
    force_scale = f_elastic + fabs(f_damping) + t_scale
    torque_scale = norm(tau_i) + norm(tau_j) + force_scale * d(case["radius_i"])
    length = max(norm(delta_t), norm(history[:3]), norm(v_t) * d(case["time_step"]), mpf("1e-30"))
    regime = "slipping" if slipping else "sticking"
    return force, tau_i, tau_j, delta_t, force_scale, torque_scale, [length] * 3, regime


def jkr_constants(youngs, radius, gamma):
    c = sqrt(4 * pi * gamma / youngs)
    a_c = cbrt(9 * pi * gamma * radius**2 / (2 * youngs) * (mpf(3) / 4 - 1 / sqrt(2)))
    delta_c = a_c**2 / radius - c * sqrt(a_c)
    return c, a_c, delta_c


def jkr_contact_radius(delta, radius, youngs, gamma):
    """The stable root of delta = a^2/R* - c sqrt(a): above a_m, where d delta/da = 0, found by
    bisection in s = sqrt(a) on [s_m, s_hi]."""
    if gamma == 0:
        return sqrt(radius * delta)
    c = sqrt(4 * pi * gamma / youngs)
    f = lambda s: s**4 / radius - c * s - delta  # noqa: E731
    low = cbrt(c * radius / 4)  # s_m: f is increasing above it
    assert f(low) < 0, "overlap below the minimum of the overlap relation"
    high = 2 * low
    while f(high) < 0:
        high *= 2
    for _ in range(400):
        middle = (low + high) / 2
        if f(middle) < 0:
            low = middle
        else:
            high = middle
    return ((low + high) / 2) ** 2


def jkr(case):
    youngs, shear, radius, mass, beta = effective_properties(case)
    p = case["parameters"]
    mu, mu_r, gamma = d(p["friction"]), d(p.get("rolling_friction", 0.0)), d(p["surface_energy"])
    delta = d(case["overlap"])
    history = vec(case["history"])
    zero = [mpf(0)] * 3
    if gamma > 0:
        c, a_c, delta_c = jkr_constants(youngs, radius, gamma)
    else:
        c, a_c, delta_c = mpf(0), mpf(0), mpf(0)
    pull_off = -mpf(3) / 2 * pi * gamma * radius
    if delta <= delta_c:
        scale = fabs(pull_off) + 4 * youngs / 3 * sqrt(radius) * fabs(delta) ** mpf(1.5) + mpf("1e-30")
        return zero, zero, zero, [mpf(0)] * 4, scale, scale * d(case["radius_i"]), [1e-30] * 4, "beyond delta_c"
    n, v, v_n, v_t = contact_inputs(case)
    a = jkr_contact_radius(delta, radius, youngs, gamma)
    adhesive = 4 * sqrt(pi * gamma * youngs) * a ** mpf(1.5)
    elastic = 4 * youngs * a**3 / (3 * radius)
    f_jkr = elastic - adhesive
    s_n, s_t = 2 * youngs * a, 8 * shear * a
    f_damping = 2 * sqrt(mpf(5) / 6) * beta * sqrt(s_n * mass) * v_n
    cohesive = f_jkr < 0
    load = fabs(f_jkr + 2 * pull_off) if cohesive else f_jkr
    f_t, delta_t, slipping, t_scale = tangential(n, v_t, d(case["time_step"]), s_t,
                                                 2 * sqrt(mpf(5) / 6) * beta * sqrt(s_t * mass), mu * load, history)
    force = [(f_jkr + f_damping) * nk + ft for nk, ft in zip(n, f_t)]
    tau_i = rolling(mu_r, fabs(f_jkr), d(case["radius_i"]), vec(case["angular_velocity_i"]))
    tau_j = rolling(mu_r, fabs(f_jkr), d(case["radius_j"]), vec(case["angular_velocity_j"])) if case["radius_j"] > 0 else zero
    force_scale = elastic + adhesive + fabs(f_damping) + t_scale
    torque_scale = norm(tau_i) + norm(tau_j) + force_scale * d(case["radius_i"])
    length = max(norm(delta_t), norm(history[:3]), norm(v_t) * d(case["time_step"]), mpf("1e-30"))
    regime = ("cohesive" if cohesive else "compressive") + (", slipping" if slipping else ", sticking")
    # The last slot keeps sqrt(a), the start of the next step's iteration.
    return force, tau_i, tau_j, delta_t + [sqrt(a)], force_scale, torque_scale, [length] * 3 + [sqrt(a)], regime


# ---------------------------------------------------------------------------------------------
# Cases

R_SEED = 1.5e-3
M_SEED = sphere_mass(SOIL, R_SEED)
DT = 1.0e-6


def base(**changes):
    case = {
        "material_i": SOIL, "material_j": SOIL,
        "parameters": {"restitution": 0.522, "friction": 0.6, "rolling_friction": 0.0},
        "time_step": DT,
        "overlap": 1e-6,
        "normal": [0.0, 0.0, 1.0],
        "relative_velocity": [0.0, 0.0, 0.0],
        "angular_velocity_i": [0.0, 0.0, 0.0],
        "angular_velocity_j": [0.0, 0.0, 0.0],
        "radius_i": R_SEED, "radius_j": R_SEED,
        "mass_i": M_SEED, "mass_j": M_SEED,
        "history": [0.0, 0.0, 0.0],
    }
    case.update(changes)
    return case


OBLIQUE = unit([0.36, -0.48, 0.8])
SKEW = unit([-0.2, 0.7, 0.3])


def hertz_mindlin_cases():
    steel_wall = dict(material_j=STEEL, radius_j=0.0, mass_j=0.0)
    return [
        ("static_tiny_overlap", "Hertz static force, 1e-9 m", base(overlap=1e-9)),
        ("static_small_overlap", "Hertz static force, 1e-7 m", base(overlap=1e-7)),
        ("static_large_overlap", "Hertz static force, 5e-5 m", base(overlap=5e-5)),
        ("approaching_damped", "normal damping opposes approach (v_n < 0)",
         base(overlap=2e-6, relative_velocity=[0.0, 0.0, -0.3])),
        ("receding_damped", "normal damping opposes separation (v_n > 0)",
         base(overlap=2e-6, relative_velocity=[0.0, 0.0, 0.3])),
        ("elastic_restitution_one", "e = 1: no damping whatever the velocity",
         base(overlap=4e-6, relative_velocity=[0.01, 0.0, -0.5],
              parameters={"restitution": 1.0, "friction": 0.6, "rolling_friction": 0.0})),
        ("tangential_sticking_rotated_history", "below the Coulomb limit; history with a normal component is rotated",
         base(overlap=3e-6, normal=OBLIQUE, relative_velocity=[0.02, 0.01, -0.005], time_step=1.4e-5,
              history=[2e-8, -1e-8, 3e-8])),
        ("tangential_slipping", "above the Coulomb limit: force truncated to mu F_n, spring shortened",
         base(overlap=3e-6, normal=OBLIQUE, relative_velocity=[0.2, 0.1, 0.05], time_step=1.4e-5,
              history=[2e-6, 1.5e-6, 0.0])),
        ("rolling_both_bodies", "rolling torque on both spheres, unequal radii and masses",
         base(overlap=5e-6, normal=SKEW, relative_velocity=[0.001, -0.002, 0.0005],
              angular_velocity_i=[3.0, -1.0, 2.0], angular_velocity_j=[-0.5, 0.25, 4.0],
              radius_i=2e-3, radius_j=1e-3, mass_i=sphere_mass(SOIL, 2e-3), mass_j=sphere_mass(SOIL, 1e-3),
              parameters={"restitution": 0.3, "friction": 0.45, "rolling_friction": 0.12})),
        ("two_materials", "soil against clay: mixed effective moduli",
         base(material_j=CLAY, overlap=8e-6, normal=OBLIQUE, relative_velocity=[-0.01, 0.03, 0.02],
              angular_velocity_i=[0.0, 5.0, 0.0], radius_j=1.2e-3, mass_j=sphere_mass(CLAY, 1.2e-3),
              time_step=5e-6, history=[1e-7, 2e-7, -1e-7],
              parameters={"restitution": 0.8, "friction": 0.7, "rolling_friction": 0.05})),
        ("wall_steel", "sphere on a steel wall (radius_j = 0): R* = R_i, m* = m_i, no torque on the wall",
         base(**steel_wall, overlap=1e-5, normal=[0.0, 0.0, 1.0], relative_velocity=[0.05, -0.02, -0.1],
              angular_velocity_i=[2.0, 1.0, 0.0], angular_velocity_j=[0.0, 0.0, 1.0], history=[1e-7, 0.0, 0.0],
              parameters={"restitution": 0.5, "friction": 0.5, "rolling_friction": 0.1})),
        ("wall_slipping", "sphere sliding on a steel wall",
         base(**steel_wall, overlap=2e-6, normal=[0.0, 0.0, 1.0], relative_velocity=[0.5, 0.0, 0.0],
              time_step=1.4e-5, history=[5e-6, 0.0, 0.0],
              parameters={"restitution": 0.5, "friction": 0.3, "rolling_friction": 0.0})),
        ("zero_overlap", "touching exactly: no force, history cleared",
         base(overlap=0.0, relative_velocity=[0.1, 0.0, -0.1], history=[1e-7, 1e-7, 0.0])),
        ("separated", "across a gap Hertz exerts nothing and forgets the contact",
         base(overlap=-1e-7, relative_velocity=[0.1, 0.0, 0.1], angular_velocity_i=[1.0, 0.0, 0.0],
              history=[1e-7, -2e-7, 0.0],
              parameters={"restitution": 0.522, "friction": 0.6, "rolling_friction": 0.1})),
    ]


def jkr_base(**changes):
    case = base(**changes)
    case["parameters"] = dict({"restitution": 0.522, "friction": 0.6, "rolling_friction": 0.0, "surface_energy": 0.4},
                              **changes.get("parameters", {}))
    if "history" not in changes:
        case["history"] = [0.0, 0.0, 0.0, 0.0]
    return case


def jkr_cases():
    # Seed material, two equal spheres: the worked numbers of physics.md.
    youngs = effective_properties(jkr_base())[0]
    radius = d(R_SEED) / 2
    gamma = d(0.4)
    c, a_c, delta_c = jkr_constants(youngs, radius, gamma)
    a_0 = cbrt(9 * pi * gamma * radius**2 / youngs)
    delta_0 = a_0**2 / radius - c * sqrt(a_0)
    a_min = (mpf(3) / 2 * radius * sqrt(pi * gamma / youngs)) ** (mpf(2) / 3)  # where F_JKR = -3 pi gamma R*
    delta_min_force = a_min**2 / radius - c * sqrt(a_min)
    dc = float(delta_c)
    wall_gamma = 0.25
    wall = dict(material_j=STEEL, radius_j=0.0, mass_j=0.0)
    youngs_wall = effective_properties(jkr_base(**wall))[0]
    _, _, delta_c_wall = jkr_constants(youngs_wall, d(R_SEED), d(wall_gamma))
    a_guess_large = float(jkr_contact_radius(d(5e-5), radius, youngs, gamma))
    return [
        ("gap_half_delta_c", "in the gap, half way to delta_c (cohesive, no contact yet)", jkr_base(overlap=0.5 * dc)),
        ("delta_c_inside", "at delta_c to within 1e-9 relative, on the side with force: the stable root a_2 "
         "(F = -1.832 pi gamma R*, not F_pullout = F_JKR(a_c)); the exact boundary is not a well-posed "
         "floating-point test, so it is bracketed by this case and the next",
         jkr_base(overlap=dc * (1 - 1e-9))),
        ("delta_c_beyond", "just beyond delta_c (1e-9 relative): no force, history cleared",
         jkr_base(overlap=dc * (1 + 1e-9), history=[1e-8, 2e-8, 0.0, float(sqrt(d(2.26e-5)))])),
        ("far_beyond_delta_c", "twice delta_c: no force, history cleared",
         jkr_base(overlap=2 * dc, relative_velocity=[0.0, 0.0, 0.1], history=[1e-8, 2e-8, 0.0, float(sqrt(d(3e-5)))])),
        ("zero_overlap", "touching exactly: F = -8/3 pi gamma R*", jkr_base(overlap=0.0)),
        ("force_minimum", "where the stable branch has its force minimum, -3 pi gamma R*",
         jkr_base(overlap=float(delta_min_force))),
        ("zero_force_overlap", "at a_0: delta = +2.107e-6 m, F_JKR = 0 (judged against the terms' size)",
         jkr_base(overlap=float(delta_0))),
        ("small_overlap", "compressive but still cohesive at 1e-6 m", jkr_base(overlap=1e-6)),
        ("large_overlap", "large overlap 5e-5 m, far into the Hertz-like regime", jkr_base(overlap=5e-5)),
        ("large_overlap_from_history", "as large_overlap, iterated from a previous contact radius 10 % low",
         jkr_base(overlap=5e-5, history=[0.0, 0.0, 0.0, float(sqrt(d(0.9 * a_guess_large)))])),
        ("gap_approaching_damped", "in the gap, approaching: damping from S_n = 2 E* a",
         jkr_base(overlap=0.3 * dc, relative_velocity=[0.0, 0.0, -0.2])),
        ("receding_damped", "overlapping, separating", jkr_base(overlap=4e-6, relative_velocity=[0.0, 0.0, 0.15])),
        ("tangential_sticking_compressive", "F_JKR > 0, below the Coulomb limit mu F_JKR; rotated history",
         jkr_base(overlap=1e-5, normal=OBLIQUE, relative_velocity=[0.02, 0.01, -0.005], time_step=1.4e-5,
                  history=[2e-8, -1e-8, 3e-8, 0.0])),
        ("tangential_slipping_compressive", "F_JKR > 0, above the Coulomb limit: |F_t| = mu F_JKR",
         jkr_base(overlap=1e-5, normal=OBLIQUE, relative_velocity=[0.2, 0.1, 0.05], time_step=1.4e-5,
                  history=[3e-6, 1e-6, 0.0, 0.0])),
        ("tangential_sticking_cohesive", "F_JKR < 0, below the cohesive Coulomb limit",
         jkr_base(overlap=0.0, normal=SKEW, relative_velocity=[0.001, 0.002, 0.0], time_step=1.4e-5,
                  history=[1e-9, 0.0, 1e-9, 0.0])),
        ("tangential_slipping_cohesive", "F_JKR < 0, above the limit: |F_t| = mu |F_JKR + 2 F_pullout|",
         jkr_base(overlap=0.0, normal=SKEW, relative_velocity=[0.3, -0.1, 0.2], time_step=1.4e-5,
                  history=[2e-6, 1e-6, -1e-6, 0.0])),
        ("tangential_slipping_gap", "in the gap (cohesive): the tangential law acts across the gap",
         jkr_base(overlap=0.5 * dc, relative_velocity=[0.4, 0.0, 0.0], time_step=1.4e-5,
                  history=[1e-6, 0.0, 0.0, 0.0])),
        ("rolling_cohesive", "rolling torque on both spheres from |F_JKR| with F_JKR < 0",
         jkr_base(overlap=-2e-7, normal=SKEW, angular_velocity_i=[3.0, -1.0, 2.0], angular_velocity_j=[-0.5, 0.25, 4.0],
                  parameters={"rolling_friction": 0.12})),
        ("rolling_compressive_unequal", "unequal spheres, compressive, rolling on both",
         jkr_base(overlap=6e-6, normal=OBLIQUE, relative_velocity=[0.001, -0.002, 0.0005],
                  angular_velocity_i=[0.0, 2.0, -1.0], angular_velocity_j=[1.0, 0.0, 0.0],
                  radius_i=2e-3, radius_j=1e-3, mass_i=sphere_mass(SOIL, 2e-3), mass_j=sphere_mass(SOIL, 1e-3),
                  parameters={"restitution": 0.3, "friction": 0.45, "rolling_friction": 0.1})),
        ("two_materials", "soil against clay, oblique, everything nonzero",
         jkr_base(material_j=CLAY, overlap=3e-6, normal=OBLIQUE, relative_velocity=[-0.01, 0.03, 0.02],
                  angular_velocity_i=[0.0, 5.0, 0.0], angular_velocity_j=[1.0, 1.0, 1.0],
                  radius_j=1.2e-3, mass_j=sphere_mass(CLAY, 1.2e-3), time_step=5e-6,
                  history=[1e-7, 2e-7, -1e-7, float(sqrt(d(4e-5)))],
                  parameters={"restitution": 0.8, "friction": 0.7, "rolling_friction": 0.05, "surface_energy": 1.5})),
        ("wall_gap", "sphere near a steel wall, across the gap (radius_j = 0, R* = R_i), rolling",
         jkr_base(**wall, overlap=0.6 * float(delta_c_wall), relative_velocity=[0.05, 0.0, 0.02],
                  angular_velocity_i=[0.0, 4.0, 0.0], angular_velocity_j=[0.0, 0.0, 2.0],
                  parameters={"surface_energy": wall_gamma, "rolling_friction": 0.1})),
        ("wall_overlap", "sphere pressed on a steel wall, sliding",
         jkr_base(**wall, overlap=3e-6, relative_velocity=[0.5, 0.0, -0.01], time_step=1.4e-5,
                  history=[4e-6, 0.0, 0.0, 0.0], parameters={"surface_energy": wall_gamma, "friction": 0.3})),
        ("wall_beyond_delta_c", "sphere beyond delta_c of the wall: nothing",
         jkr_base(**wall, overlap=1.01 * float(delta_c_wall), parameters={"surface_energy": wall_gamma})),
        ("gamma_zero", "surface energy 0: Hertz-Mindlin exactly (compare hertz_mindlin.yaml's two_materials)",
         jkr_base(material_j=CLAY, overlap=8e-6, normal=OBLIQUE, relative_velocity=[-0.01, 0.03, 0.02],
                  angular_velocity_i=[0.0, 5.0, 0.0], radius_j=1.2e-3, mass_j=sphere_mass(CLAY, 1.2e-3),
                  time_step=5e-6, history=[1e-7, 2e-7, -1e-7, 0.0],
                  parameters={"restitution": 0.8, "friction": 0.7, "rolling_friction": 0.05, "surface_energy": 0.0})),
        ("gamma_zero_gap", "surface energy 0 across a gap: nothing", jkr_base(overlap=-1e-9,
                                                                             parameters={"surface_energy": 0.0})),
    ]


# ---------------------------------------------------------------------------------------------
# Output


def number(x):
    return repr(float(x))


def vector(values):
    return "[" + ", ".join(number(x) for x in values) + "]"


def write(model, cases, compute, header):
    lines = [
        "# SPDX-License-Identifier: MIT",
        f"# Golden contact forces for the '{model}' contact model. Generated by generate_golden.py",
        "# (mpmath, 50 digits, from design/physics.md); edit the script, not this file.",
    ] + [f"# {line}" for line in header] + [
        "# Each case: the inputs of one contact (SI), the history before the step, and what the model",
        "# must return: force on body i, torques besides the moment of the force, history after the",
        "# step. A quantity q passes when every component has |q - expected| <= tolerance * scale.",
        f"model: {model}",
        f"tolerance: {TOLERANCE!r}",
        "cases:",
    ]
    for name, note, case in cases:
        force, tau_i, tau_j, history, force_scale, torque_scale, history_scale, regime = compute(case)
        lines += [
            f"  - name: {name}",
            f"    note: \"{note} [{regime}]\"",
        ]
        for key in ("material_i", "material_j"):
            m = case[key]
            lines.append(f"    {key}: {{density: {number(m['density'])}, shear_modulus: {number(m['shear_modulus'])}, "
                         f"poisson_ratio: {number(m['poisson_ratio'])}}}")
        params = ", ".join(f"{k}: {number(v)}" for k, v in case["parameters"].items())
        lines.append(f"    parameters: {{{params}}}")
        for key in ("time_step", "overlap"):
            lines.append(f"    {key}: {number(case[key])}")
        for key in ("normal", "relative_velocity", "angular_velocity_i", "angular_velocity_j"):
            lines.append(f"    {key}: {vector(case[key])}")
        for key in ("radius_i", "radius_j", "mass_i", "mass_j"):
            lines.append(f"    {key}: {number(case[key])}")
        lines.append(f"    history: {vector(case['history'])}")
        lines += [
            "    expected:",
            f"      force: {vector(force)}",
            f"      torque_i: {vector(tau_i)}",
            f"      torque_j: {vector(tau_j)}",
            f"      history: {vector(history)}",
            f"      force_scale: {number(force_scale)}",
            f"      torque_scale: {number(torque_scale)}",
            f"      history_scale: {vector(history_scale)}",
        ]
    (HERE / f"{model}.yaml").write_text("\n".join(lines) + "\n")
    print(f"wrote {model}.yaml: {len(cases)} cases")


def main():
    write("hertz_mindlin", hertz_mindlin_cases(), hertz_mindlin,
          ["Hertz-Mindlin (no slip) with constant directional rolling torque. History: delta_t (3)."])
    write("jkr", jkr_cases(), jkr,
          ["Hertz-Mindlin with JKR cohesion (EDEM formulation). History: delta_t (3), sqrt(a) of the contact radius a.",
           "Seed material (G = 1.15e7 Pa, nu = 0.41, R = 1.5 mm, gamma = 0.4 J/m^2) unless a case says",
           "otherwise: delta_c = -1.733e-6 m, zero-force overlap +2.107e-6 m."])


if __name__ == "__main__":
    main()
