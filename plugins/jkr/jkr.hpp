// SPDX-License-Identifier: MIT
#pragma once
// Hertz–Mindlin with JKR cohesion (EDEM's "Hertz-Mindlin with JKR Cohesion"), the soil–soil
// reference model, exactly as in the project's physics reference (plugins/physics.md), which
// corrects the typos of the seed paper's printed equations (4), (5) and (10).
//
// Normal law. gamma: surface energy, a: contact radius; the elastic normal force and the
// overlap are both given through a:
//   F_JKR   = -4 sqrt(pi gamma E*) a^(3/2) + 4 E* a^3 / (3 R*)
//   delta_n = a^2 / R* - sqrt(4 pi gamma a / E*)  =  a^2 / R* - c sqrt(a),  c = sqrt(4 pi gamma / E*)
// Given delta_n, a is the root on the stable branch: the one above a_c (and above a_m, where
// d delta_n / da = 0, a_m^3 = pi gamma R*^2 / (4 E*)); for delta_n > delta_c it is unique.
// Written with s = sqrt(a), the overlap relation is the quartic r(s) = s^4 - c R* s - R* delta_n = 0,
// convex in s, with the stable root where its slope 4 s^3 - c R* is positive. It is solved by
// Halley's variant of Newton's method (cubic instead of quadratic convergence for a few more
// multiplies; plain Newton steps where the curvature correction is large; no pow or cbrt in the
// loop), started from the previous step's sqrt(a) kept as history, and safeguarded by a bracket that
// every iterate tightens: a step that would leave the bracket or more than double s, or an
// iterate on the unstable side, falls back to bisection (or doubling while no upper bound is
// known), so the iteration cannot diverge. Without usable history (first touch), or when the
// history is more than about 10 % off (a large jump in one step), it starts from a closed-form
// estimate instead (one cube root, a few square roots). Measured (tests/physics/test_jkr.cpp):
// at most 4 iterations from the previous step along collisions at the paper's time step and
// slow load cycles (2.1-2.4 on average), at most 4 from any start.
// The force is then evaluated as F_JKR = 2/3 E* a (2 delta_n - c sqrt(a)), the same F_JKR with
// a^2/R* replaced through the overlap relation, which needs no division by R*.
//
// Across a gap the force acts down to the negative overlap delta_c, zero below (EDEM's
// non-hysteretic behaviour: a force wherever delta_n > delta_c, approaching or separating):
//   a_c     = [ (9 pi gamma R*^2 / (2 E*)) (3/4 - 1/sqrt(2)) ]^(1/3)
//   delta_c = a_c^2 / R* - c sqrt(a_c)  =  -kappa R*^(1/3)        (kappa > 0, per material pair)
//   F_pullout = F_JKR(a_c) = -3/2 pi gamma R*
// delta_c is tested as delta_n^3 > -kappa^3 R*, so a contact needs no cube root of its R*;
// interaction_range(R*) reports |delta_c(R*)| for the core's search.
// Note: a_c lies below a_m, on the unstable side. The stable root at delta_n -> delta_c+ is
// a_2 ~ 1.08 a_m, where F_JKR = -1.832 pi gamma R*, and along the stable branch F_JKR has its
// minimum -3 pi gamma R* (at delta_n ~ 0.48 delta_c). So -3/2 pi gamma R* is F_JKR at a = a_c,
// an identity of the equations, not the force this model exerts at delta_c, nor the largest
// tensile force in a slow pull-off (that is 3 pi gamma R*).
//
// Damping and tangential law of Hertz–Mindlin with stiffnesses from the contact radius:
//   S_n = 2 E* a,  F_n^d = 2 sqrt(5/6) beta sqrt(S_n m*) v_n      (beta <= 0: opposes v_n)
//   S_t = 8 G* a,  F_t = -S_t delta_t,  F_t^d = 2 sqrt(5/6) beta sqrt(S_t m*) v_t
// Coulomb limit |F_t + F_t^d| <= mu_s L (on sliding the spring is truncated so its elastic part
// equals the limit), where the load L is, with F_JKR the elastic normal force (damping
// excluded, as in Hertz–Mindlin):
//   F_JKR >= 0 (compressive):  L = F_JKR
//   F_JKR <  0 (cohesive):     L = |F_JKR + 2 F_pullout| = |F_JKR| + 3 pi gamma R*
// i.e. physics.md's rule taken literally with F_pullout = -3/2 pi gamma R* (negative), so a
// cohesive contact resists shear, the more the harder it is pulled. L jumps from 0 to
// 3 pi gamma R* where F_JKR changes sign; that is the rule as specified.
// Rolling friction as in Hertz–Mindlin: tau_i = -mu_r |F_JKR| R_i omega_hat_i (and likewise on j
// unless j is a wall), with the magnitude of the elastic normal force.
// gamma = 0 takes Hertz–Mindlin's own expressions, so it agrees with the hertz_mindlin plugin
// to round-off (bit for bit while the two keep the same expressions).
//
// Options (off by default; off, the model is bit for bit the one above):
//
// rolling_model = "epsd": the elastic-plastic spring-dashpot rolling resistance of J. Ai, J.-F.
//   Chen, J. M. Rotter, J. Y. Ooi, Powder Technol. 206 (2011) 269-282 (model type C) in place of
//   the constant torque, with k_n = S_n = 2 E* a and the full mobilisation torque
//   M^m = mu_r R* |F_JKR| (the same magnitude of the elastic force as the constant torque uses).
//   Equations in tilth/plugin/hertzian.hpp (epsd_rolling_torque, RollingInertia).
//
// rolling_model = "cdt": LIGGGHTS' constant directional torque, as in Hertz–Mindlin
//   (hertzian.hpp, cdt_rolling_torque), with |F_JKR|.
//
// plasticity_ratio lambda in (0, 1): a plastic offset of the overlap, in the manner of the
//   hysteretic loading/unloading laws of O. R. Walton, R. L. Braun, J. Rheol. 30 (1986) 949-980
//   and of the plasticity ratio of the Edinburgh elasto-plastic adhesion model (EEPA), S. C.
//   Thakur, J. P. Morrissey, J. Sun, J. F. Chen, J. Y. Ooi, Granular Matter 16 (2014) 383-400. This
//   is a plastic-offset Hertz/JKR, not EEPA itself (EEPA's branches are power laws of the overlap
//   with a constant pull-off offset):
//     delta_max = the largest overlap of the contact, delta_p = lambda (delta_max - delta_0)+ (history),
//     and the whole JKR/Hertz law above (force, contact radius, S_n and S_t for damping and the
//     tangential spring, the Coulomb and rolling limits) is evaluated on the elastic overlap
//     delta_e = delta_n - delta_p.
//   delta_0 is the zero-force overlap of JKR (physics.md: a_0 = (9 pi gamma R*^2 / E*)^(1/3),
//   delta_0 = a_0^2 / R* - sqrt(4 pi gamma a_0 / E*)), 0 without cohesion. Without cohesion this
//   is delta_p = lambda delta_max: loading follows F = K ((1 - lambda) delta)^(3/2), unloading
//   F = K (delta - lambda delta_max)^(3/2), K = 4/3 E* sqrt(R*), so the work returned over the work
//   stored is ((1 - lambda) delta_max)^(5/2) / ((1 - lambda)^(3/2) delta_max^(5/2)) = 1 - lambda, and
//   with no viscous damping (restitution 1) the coefficient of restitution is sqrt(1 - lambda) at
//   any impact speed (EEPA's linear case gives the same closed form).
//   Why delta_0 with cohesion: with delta_p = lambda delta_max the contact would end earlier on the
//   way out (at delta_c + delta_p) than its attraction began on the way in (at delta_c), and for a
//   shallow contact (delta_max below delta_0, where F_JKR < 0) the cycle would return more energy
//   than it took: the kinetic energy change of a cycle is -lambda/(1 - lambda) times the integral
//   of F_JKR from 0 to (1 - lambda) delta_max, positive when that integral is. Counting the plastic
//   overlap from delta_0, where the contact starts to push, the change of a cycle is
//     Delta KE = -lambda/(1 - lambda) integral_{delta_0}^{x_m} F_JKR(x) dx <= 0,
//     x_m = delta_0 + (1 - lambda)(delta_max - delta_0),
//   never positive, and a contact that is pulled in but never pressed past delta_0 stays elastic.
//   The spheres then leave with kinetic energy integral_{delta_c}^{x_m} F_JKR (stable branch) or
//   stay stuck when that is negative: the sticking speed is sqrt(2 lambda W / ((1 - lambda) m*)),
//   W = -integral_{delta_c}^{delta_0} F_JKR, the depth of the JKR well.
//   The elastic contact ends when delta_e <= delta_c (delta_e <= 0 without cohesion): the force
//   then drops to zero from its stable-branch value, as at delta_c without plasticity, and
//   approaching again it returns at the same delta_e (non-hysteretic, like EDEM's JKR). delta_p
//   is kept until delta_n itself falls to delta_c (0 without cohesion), so the flattened
//   surfaces do not spring back while they still overlap.
//   The pull-off force (largest tension, 3 pi gamma R*) does not grow with plastic loading here:
//   JKR's pull-off depends on gamma and R* only, and the offset leaves R* as it is.
//
// liquid_bridge_volume_ratio > 0: a capillary liquid bridge (Willett et al., Langmuir 16 (2000)
//   9396-9405; rupture distance of Lian, Thornton & Adams, J. Colloid Interface Sci. 161 (1993)
//   138-147) whose attraction is added to the normal force; equations and hysteresis in
//   hertzian.hpp (LiquidBridge). It sees the undeformed surfaces, separation S = -delta_n (a
//   plastic dent of micrometres is neglected against the bridge). interaction_range reports the
//   larger of |delta_c| and the rupture distance.
//
// History (all zero at first touch; the first group is cleared when the elastic contact ends):
//   [0..2] delta_t, the tangential spring (m), rotated into the current tangent plane each step
//   [3]    sqrt(a), the root of the last step's contact radius (m^(1/2)), the start of the next
//          step's iteration (kept as the root the iteration works in: no square root per step)
//   with rolling_model = epsd: 3 more, the rolling spring torque M^k (N m)
//   with plasticity: 1 more, delta_p (m), from which delta_max = delta_0 + delta_p / lambda
//   with a liquid bridge: 1 more, the bridge state (1 while a bridge exists)
// So 4 doubles by default, up to 9 with every option.
// Parameters: restitution (0, 1], friction >= 0, rolling_friction >= 0 (default 0),
// surface_energy gamma >= 0 (J/m^2; required), plasticity_ratio in [0, 1) (default 0),
// rolling_model, rolling_stiffness_factor, rolling_damping_ratio, liquid_bridge_volume_ratio,
// surface_tension, liquid_contact_angle (hertzian.hpp gives their ranges and defaults).
//
// Sources: plugins/physics.md (the equations and worked numbers); K. L. Johnson, K. Kendall,
// A. D. Roberts, Proc. R. Soc. Lond. A 324 (1971) 301 (the JKR relations); DEM Solutions,
// EDEM Theory Reference Guide, "Hertz-Mindlin with JKR Cohesion" (delta_c, a_c, F_pullout, the
// Coulomb load); Halley's iteration, the second-order Householder method (A. S. Householder, The
// Numerical Treatment of a Single Nonlinear Equation, McGraw-Hill, 1970).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>

#include "tilth/plugin/hertzian.hpp"

namespace tilth::plugins {

// Upper limit of the iteration, a safeguard only: a root above delta_c takes at most 4.
inline constexpr int jkr_max_iterations = 64;

// c = sqrt(4 pi gamma / E*) (m^(1/2)), the adhesive term of the overlap relation.
inline double jkr_adhesion_coefficient(double youngs, double surface_energy) noexcept {
  return std::sqrt(4.0 * std::numbers::pi * surface_energy / youngs);
}

// F_JKR(a) (N) in the printed form.
inline double jkr_normal_force(double contact_radius, double effective_radius, double youngs, double surface_energy) noexcept {
  const double a = contact_radius;
  return -4.0 * std::sqrt(std::numbers::pi * surface_energy * youngs) * a * std::sqrt(a) +
         4.0 * youngs * a * a * a / (3.0 * effective_radius);
}

// delta_n(a) (m).
inline double jkr_overlap(double contact_radius, double effective_radius, double youngs, double surface_energy) noexcept {
  const double a = contact_radius;
  return a * a / effective_radius - std::sqrt(4.0 * std::numbers::pi * surface_energy * a / youngs);
}

// a_c (m), where the force ends.
inline double jkr_critical_contact_radius(double effective_radius, double youngs, double surface_energy) noexcept {
  return std::cbrt(9.0 * std::numbers::pi * surface_energy * effective_radius * effective_radius / (2.0 * youngs) *
                   (0.75 - 1.0 / std::numbers::sqrt2));
}

// delta_c (m, <= 0): the most negative overlap at which the force still acts.
inline double jkr_critical_overlap(double effective_radius, double youngs, double surface_energy) noexcept {
  return jkr_overlap(jkr_critical_contact_radius(effective_radius, youngs, surface_energy), effective_radius, youngs,
                     surface_energy);
}

// F_pullout = -3/2 pi gamma R* (N), which equals F_JKR(a_c).
inline double jkr_pull_off_force(double effective_radius, double surface_energy) noexcept {
  return -1.5 * std::numbers::pi * surface_energy * effective_radius;
}

// a_0 = (9 pi gamma R*^2 / E*)^(1/3) (m), where F_JKR = 0 on the stable branch.
inline double jkr_zero_force_contact_radius(double effective_radius, double youngs, double surface_energy) noexcept {
  return std::cbrt(9.0 * std::numbers::pi * surface_energy * effective_radius * effective_radius / youngs);
}

namespace jkr_detail {

// An upper bound of the stable root of s^4 = q s + p. At s = max((2p)^(1/4), (2q)^(1/3)) the left
// side is at least 2 max(p, q s) >= q s + p, so the root lies below; s <- (q s + p)^(1/4), an
// increasing map that fixes the root, keeps that an upper bound and tightens it.
inline double upper_bound(double p, double q) noexcept {
  const double s = std::max(std::sqrt(std::sqrt(2.0 * std::max(p, 0.0))), std::cbrt(2.0 * q));
  const double power = q * s + p;
  return power > 0.0 ? std::sqrt(std::sqrt(power)) : s;
}

// A start for the stable root without history: within a few per cent of it, so that three
// iterations follow. Costs a cube root and a few square roots, so it is taken only at first
// touch or when the history is far off. In units of s_m, where r' = 0 (4 s_m^3 = q), the
// quartic reads x^4 - 4 x - t = 0 with t = p / s_m^4, and with x = 1 + z:
// z^2 (6 + 4 z + z^2) = 3 + t. In the gap (t <= 0, 0 <= z < 0.59) two fixed-point steps of
// z = sqrt((3 + t) / (6 + 4 z + z^2)) from z = 0 are close; in compression the upper bound is.
inline double fresh_start(double p, double q) noexcept {
  if (p > 0.0) return upper_bound(p, q);
  const double s_m = std::cbrt(0.25 * q);
  const double s_m2 = s_m * s_m;
  const double excess = std::max(3.0 + p / (s_m2 * s_m2), 0.0);  // 0 at the minimum of the relation
  double z = std::sqrt(excess / 6.0);
  z = std::sqrt(excess / (6.0 + z * (4.0 + z)));
  return s_m * (1.0 + z);
}

// The stable root s = sqrt(a) of r(s) = s^4 - q s - p (q = c R* > 0, p = R* delta_n), started
// from `s` (the previous step's). Writes the number of residual evaluations into `iterations`
// when given. Requires delta_n above the minimum of the overlap relation (delta_c is above it);
// below it, where no root exists, returns the point of closest approach, where r' = 0.
// Relative step below which the next error is under a unit in the last place: Halley's error
// is about C e^3 and Newton's K e^2 with C < 200, K < 13 on the stable branch above delta_c.
inline constexpr double halley_tolerance = 5e-7, newton_tolerance = 2e-9;
// A previous value off by more than this (relative Newton step) is replaced by fresh_start:
// from there 3 iterations follow, fewer than from a start that far.
inline constexpr double restart_step = 0.1;

inline double stable_root(double p, double q, double s, int* iterations) noexcept {
  constexpr double bracket_tolerance = 4.0 * std::numeric_limits<double>::epsilon();
  constexpr double infinity = std::numeric_limits<double>::infinity();
  // A usable start lies on the stable side (positive slope) and not far above the root (s^4 at
  // most 16 (q s + p), i.e. s at most twice the fixed point of s <- (q s + p)^(1/4), which also
  // keeps s^4 finite); anything else (no history: 0; NaN; a stale or corrupted value) starts
  // fresh.
  const double guess_cubed = s * s * s;
  const bool from_history = s > 0.0 && 4.0 * guess_cubed > q && guess_cubed * s < infinity &&
                            guess_cubed * s <= 16.0 * (q * s + p);
  if (!from_history) s = fresh_start(p, q);
  double lower = 0.0, upper = infinity;
  int count = 0;
  while (count < jkr_max_iterations) {
    ++count;
    const double s2 = s * s;
    const double residual = s2 * s2 - q * s - p;
    const double slope = 4.0 * s2 * s - q;
    // On the stable side (slope > 0) the sign of r tells on which side of the root s lies;
    // on the unstable side s is below the stable root whatever r says.
    if (slope > 0.0 && residual >= 0.0)
      upper = std::min(upper, s);
    else
      lower = std::max(lower, s);
    double next = 0.0;
    bool converged = false;
    bool accepted = slope > 0.0;
    if (accepted) {
      // Written with one division: Newton's step r/r', Halley's r r' / (r'^2 - r r''/2), r'' = 12 s^2.
      const double half_curvature = 6.0 * s2 * residual;
      const double slope2 = slope * slope;
      if (count == 1 && from_history && std::abs(residual) > restart_step * s * slope) {
        next = fresh_start(p, q);  // the history is far off: start afresh
      } else {
        // Halley near the root (curvature correction under a half); far from it Newton is safer.
        const bool halley = std::abs(half_curvature) < 0.5 * slope2;
        const double step = halley ? residual * slope / (slope2 - half_curvature) : residual / slope;
        next = s - step;
        converged = std::abs(step) <= (halley ? halley_tolerance : newton_tolerance) * next;
        // Inside the bracket, and at most doubling, so a step from near the flat point cannot fly off.
        accepted = next >= lower && next <= upper && next <= 2.0 * s;
      }
    }
    if (!accepted) {
      const bool bracketed = upper < infinity;
      next = bracketed ? 0.5 * (lower + upper) : 2.0 * std::max(s, lower);  // bisect, or search upwards
      converged = bracketed && upper - lower <= bracket_tolerance * upper;
    }
    s = next;
    if (converged) break;
  }
  if (iterations != nullptr) *iterations = count;
  return s;
}

// stable_root of the lanes in `wanted`, four contacts at once (0 in the others): the same
// operations as one at a time along the usual path (a usable previous value, Halley or Newton
// steps inside the bracket, converged within three steps), and stable_root itself for a lane
// that leaves it, so the roots are the same bit for bit. Always inlined (it takes Lanes by value:
// see lanes.hpp).
[[nodiscard, gnu::always_inline]] inline plugin::Lanes stable_root_in_lanes(plugin::Lanes p, plugin::Lanes q, plugin::Lanes start,
                                                                           plugin::LaneMask wanted) noexcept {
  using plugin::Lanes, plugin::LaneMask, plugin::select, plugin::splat, plugin::magnitude, plugin::any;
  constexpr double infinity = std::numeric_limits<double>::infinity();
  constexpr int usual_steps = 3;
  Lanes s = start;
  const Lanes guess_cubed = s * s * s;
  const LaneMask from_history = (s > 0.0) & (4.0 * guess_cubed > q) & (guess_cubed * s < infinity) & (guess_cubed * s <= 16.0 * (q * s + p));
  LaneMask open = wanted & from_history;   // on the usual path, not converged yet
  LaneMask left = wanted & ~from_history;  // for stable_root
  Lanes root = splat<Lanes>(0.0), lower = splat<Lanes>(0.0), upper = splat<Lanes>(infinity);
  for (int count = 1; count <= usual_steps && any(open); ++count) {
    const Lanes s2 = s * s;
    const Lanes residual = s2 * s2 - q * s - p;
    const Lanes slope = 4.0 * s2 * s - q;
    const LaneMask above = (slope > 0.0) & (residual >= 0.0);
    upper = select(above, select(s < upper, s, upper), upper);
    lower = select(above, lower, select(lower < s, s, lower));
    LaneMask usual = slope > 0.0;
    if (count == 1) usual &= ~(magnitude(residual) > restart_step * s * slope);
    const Lanes half_curvature = 6.0 * s2 * residual;
    const Lanes slope2 = slope * slope;
    const LaneMask halley = magnitude(half_curvature) < 0.5 * slope2;
    // One division of the chosen operands: the operation of the chosen step.
    const Lanes step = select(halley, residual * slope, residual) / select(halley, slope2 - half_curvature, slope);
    const Lanes next = s - step;
    const LaneMask converged = magnitude(step) <= select(halley, splat<Lanes>(halley_tolerance), splat<Lanes>(newton_tolerance)) * next;
    usual &= (next >= lower) & (next <= upper) & (next <= 2.0 * s);
    left |= open & ~usual;
    open &= usual;
    root = select(open & converged, next, root);
    open &= ~converged;
    s = next;
  }
  left |= open;
  for (std::size_t l = 0; l < plugin::lane_count; ++l)
    if (left[l] != 0) root[l] = stable_root(p[l], q[l], start[l], nullptr);
  return root;
}

}  // namespace jkr_detail

// The contact radius a (m) on the stable branch for an overlap delta_n > delta_c, iterated from
// `contact_radius_guess` (the previous step's a; 0 or anything unusable selects the first-touch
// start). gamma = 0 gives Hertz's sqrt(R* delta_n) (0 for delta_n <= 0) without iterating.
inline double jkr_contact_radius(double overlap, double effective_radius, double youngs, double surface_energy,
                                 double contact_radius_guess, int* iterations = nullptr) noexcept {
  const double q = jkr_adhesion_coefficient(youngs, surface_energy) * effective_radius;
  if (!(q > 0.0)) {
    if (iterations != nullptr) *iterations = 0;
    return overlap > 0.0 ? std::sqrt(effective_radius * overlap) : 0.0;
  }
  const double s = jkr_detail::stable_root(effective_radius * overlap, q, std::sqrt(contact_radius_guess), iterations);
  return s * s;
}

class Jkr final : public abi::ContactModel {
 public:
  explicit Jkr(const abi::PairSetup& setup) {
    plugin::ParameterReader parameters(setup.parameters);
    const double restitution = parameters.number("restitution", 1e-6, 1.0);
    friction_ = parameters.number("friction", 0.0, 1e6);
    rolling_ = plugin::read_rolling_parameters(parameters);
    rolling_friction_ = rolling_.friction;
    const double surface_energy = parameters.number("surface_energy", 0.0, std::numeric_limits<double>::max());
    plasticity_ratio_ = parameters.number_or("plasticity_ratio", 0.0, 0.0, 1.0);
    if (!(plasticity_ratio_ < 1.0)) throw plugin::ParameterError("parameter 'plasticity_ratio': must be below 1 (1 would leave no elastic overlap)");
    inverse_plasticity_ratio_ = plasticity_ratio_ > 0.0 ? 1.0 / plasticity_ratio_ : 0.0;
    const plugin::LiquidBridge bridge = plugin::read_liquid_bridge(parameters);
    parameters.finish(std::string("restitution, friction, ") + plugin::rolling_parameter_names + ", surface_energy, plasticity_ratio, " +
                      plugin::liquid_bridge_parameter_names);
    youngs_ = plugin::effective_youngs_modulus(setup.material_i, setup.material_j);
    shear_ = plugin::effective_shear_modulus(setup.material_i, setup.material_j);
    damping_factor_ = 2.0 * std::sqrt(5.0 / 6.0) * plugin::damping_ratio(restitution);
    sqrt_2_youngs_ = std::sqrt(2.0 * youngs_);
    sqrt_8_shear_ = std::sqrt(8.0 * shear_);
    cohesive_ = surface_energy > 0.0;
    adhesion_ = jkr_adhesion_coefficient(youngs_, surface_energy);
    two_thirds_youngs_ = 2.0 / 3.0 * youngs_;
    double_pull_off_per_radius_ = 2.0 * jkr_pull_off_force(1.0, surface_energy);
    // delta_c scales as R*^(1/3): kappa = -delta_c(1 m).
    critical_gap_per_cbrt_radius_ = -jkr_critical_overlap(1.0, youngs_, surface_energy);
    critical_gap_cubed_per_radius_ = critical_gap_per_cbrt_radius_ * critical_gap_per_cbrt_radius_ * critical_gap_per_cbrt_radius_;
    // The zero-force overlap delta_0 also scales as R*^(1/3) (0 for gamma = 0).
    zero_force_overlap_per_cbrt_radius_ =
        cohesive_ ? jkr_overlap(jkr_zero_force_contact_radius(1.0, youngs_, surface_energy), 1.0, youngs_, surface_energy) : 0.0;

    rolling_inertia_ = plugin::RollingInertia(setup.material_i.density, setup.material_j.density);
    bridge_ = bridge;
    bridge_law_ = plugin::LiquidBridgeLaw(bridge);
    // Extra history only for the options that are on: the contact's own slots first (cleared
    // when it ends), then those that outlive a separation.
    history_slots_ = lane_contact_slots;
    if (rolling_.epsd()) rolling_slot_ = std::exchange(history_slots_, history_slots_ + 3);
    contact_slots_ = history_slots_;
    if (plasticity_ratio_ > 0.0) plastic_slot_ = std::exchange(history_slots_, history_slots_ + 1);
    if (bridge_.enabled()) bridge_slot_ = std::exchange(history_slots_, history_slots_ + 1);
  }
  [[nodiscard]] std::size_t history_slots() const noexcept override { return history_slots_; }
  [[nodiscard]] double interaction_range(double effective_radius) const noexcept override {
    const double jkr_range = cohesive_ && effective_radius > 0.0 ? critical_gap_per_cbrt_radius_ * std::cbrt(effective_radius) : 0.0;
    // The bridge's reach is that of two spheres of the largest radius, which the core passes here.
    return std::max(jkr_range, bridge_.range(effective_radius));
  }

  void compute(const abi::ContactBatch& batch) const noexcept override {
    // The options are chosen once per batch; each set is its own compiled loop. Without the
    // epsd rolling spring, plasticity and the bridge the contact has no branch on its data
    // beyond the contact radius's iteration (one contact at a time) and runs on four contacts at
    // a time (tilth/plugin/lanes.hpp).
    switch (const unsigned chosen = options(); chosen) {
      case 0U: return run_in_lanes<0U>(batch);
      case cdt_option: return run_in_lanes<cdt_option>(batch);
      case constant_option: return run_in_lanes<constant_option>(batch);
      default: return run_one_by_one(chosen, batch);
    }
  }

  // One contact (T = double) or four (T = Lanes, without epsd, plasticity and the bridge).
  // Always inlined, so that the batch loop's AVX2 form compiles it for AVX2.
  template <unsigned options, class T>
  [[gnu::always_inline]] void contact(const plugin::ContactStateOf<T>& c, plugin::ContactResultOf<T> out, T* history) const noexcept {
    constexpr bool epsd = (options & epsd_option) != 0U, plastic = (options & plastic_option) != 0U,
                   wet = (options & bridge_option) != 0U;
    constexpr bool cdt = (options & cdt_option) != 0U, constant = (options & constant_option) != 0U;
    constexpr bool in_lanes = !std::is_same_v<T, double>;
    using plugin::select, plugin::splat;
    const T overlap = c.overlap;
    const T* n = c.normal;
    // The bridge sees the undeformed surfaces (separation -delta_n) and its own state only.
    double pull = 0.0;
    if constexpr (wet) pull = bridge_law_(overlap, c.radius_i, c.radius_j, c.effective_radius, history[bridge_slot_]);
    // The overlap the JKR/Hertz law sees: delta_n, or with plasticity delta_n - delta_p.
    T elastic_overlap = overlap;
    if constexpr (plastic) elastic_overlap = overlap - plastic_overlap(overlap, c.effective_radius, history[plastic_slot_]);
    // delta_e > delta_c = -kappa R*^(1/3), compared cubed (cubing is monotonic; also false for
    // NaN); without cohesion delta_e > 0.
    const auto elastic = cohesive_ ? elastic_overlap * elastic_overlap * elastic_overlap > -critical_gap_cubed_per_radius_ * c.effective_radius
                                   : elastic_overlap > 0.0;
    if constexpr (!in_lanes) {
      if (!elastic) {
        for (int k = 0; k < 3; ++k) out.force[k] = out.torque_i[k] = out.torque_j[k] = 0.0;
        end_contact<options>(overlap, c.effective_radius, pull, n, history, out);
        return;
      }
    }
    T a, f_elastic;
    if (cohesive_) {
      T s{};
      if constexpr (in_lanes) {
        s = jkr_detail::stable_root_in_lanes(c.effective_radius * elastic_overlap, adhesion_ * c.effective_radius, history[3], elastic);
      } else {
        s = jkr_detail::stable_root(c.effective_radius * elastic_overlap, adhesion_ * c.effective_radius, history[3], nullptr);
      }
      history[3] = s;
      a = s * s;
      f_elastic = two_thirds_youngs_ * a * (2.0 * elastic_overlap - adhesion_ * s);
    } else {
      // Hertz, in Hertz–Mindlin's own expressions.
      const T pressed = select(elastic, elastic_overlap, splat<T>(0.0));
      a = plugin::square_root(c.effective_radius * pressed);
      f_elastic = 4.0 / 3.0 * youngs_ * a * pressed;
      history[3] = plugin::square_root(a);  // as with cohesion, though nothing here iterates from it
    }

    const T* v = c.relative_velocity;
    const T v_n = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
    // sqrt(S m*) for S_n = 2 E* a and S_t = 8 G* a share sqrt(a m*) (Hertz–Mindlin's expressions).
    const T radius_mass = plugin::square_root(a * c.effective_mass);
    // beta <= 0, so damping_factor_ <= 0: the damping force opposes v_n.
    T f_normal = f_elastic + damping_factor_ * sqrt_2_youngs_ * radius_mass * v_n;
    if constexpr (wet) f_normal -= pull;
    T force[3], torque_i[3] = {}, torque_j[3] = {};
    for (int k = 0; k < 3; ++k) force[k] = f_normal * n[k];

    // Coulomb load: F_JKR, or |F_JKR + 2 F_pullout| when the contact is cohesive.
    const T load = select(f_elastic < 0.0, f_elastic + double_pull_off_per_radius_ * c.effective_radius, f_elastic);
    const T v_t[3] = {v[0] - v_n * n[0], v[1] - v_n * n[1], v[2] - v_n * n[2]};
    const T s_t = 8.0 * shear_ * a;
    plugin::TangentialSpring::apply(n, v_t, c.time_step, s_t, damping_factor_ * sqrt_8_shear_ * radius_mass,
                                    friction_ * plugin::magnitude(load), history, force);
    if constexpr (epsd) {
      // S_n = 2 E* a with the JKR contact radius a; the limit uses |F_JKR|.
      plugin::hertzian_epsd_rolling(rolling_, youngs_, a, f_elastic, rolling_inertia_(c.radius_i, c.radius_j, c.effective_mass), c,
                                    history + rolling_slot_, plugin::ContactResult{force, torque_i, torque_j});
    } else if constexpr (cdt) {
      plugin::cdt_rolling_torque(rolling_friction_, plugin::magnitude(f_elastic), c.effective_radius, n, c.angular_velocity_i,
                                 c.angular_velocity_j, torque_i, torque_j);
    } else if constexpr (constant) {
      plugin::constant_rolling_torques(rolling_friction_, plugin::magnitude(f_elastic), c, torque_i, torque_j);
    }
    // The lanes whose elastic contact ended get what end_contact gives them (no bridge, no
    // plasticity here): no force, and the contact's slots cleared.
    plugin::put_contact_result(elastic, force, torque_i, torque_j, out);
    if constexpr (in_lanes)
      for (std::size_t k = 0; k < lane_contact_slots; ++k) history[k] = select(elastic, history[k], splat<T>(0.0));
  }

 private:
  // Rolling resistance (hertzian.hpp), plasticity and the bridge.
  static constexpr unsigned epsd_option = plugin::epsd_rolling_option, cdt_option = plugin::cdt_rolling_option,
                            constant_option = plugin::constant_rolling_option, plastic_option = plugin::rolling_option_bits,
                            bridge_option = 2U * plugin::rolling_option_bits;
  static constexpr unsigned option_sets = 4U * plugin::rolling_option_bits;
  static constexpr std::size_t lane_contact_slots = 4;  // delta_t and sqrt(a): history_slots_ without options

  [[nodiscard]] unsigned options() const noexcept {
    return plugin::rolling_option(rolling_) | (plasticity_ratio_ > 0.0 ? plastic_option : 0U) | (bridge_.enabled() ? bridge_option : 0U);
  }

  // The loop compiled for the given options, found by going through the option sets in turn.
  template <unsigned options = 0U>
  void run_one_by_one(unsigned chosen, const abi::ContactBatch& batch) const noexcept {
    if constexpr (options < option_sets) {
      if (chosen != options) return run_one_by_one<options + 1>(chosen, batch);
      plugin::for_each_contact(batch, [this](const plugin::ContactState& c, plugin::ContactResult out, double* history) {
        contact<options>(c, out, history);
      });
    }
  }
  template <unsigned options>
  void run_in_lanes(const abi::ContactBatch& batch) const noexcept {
    plugin::for_each_contact_in_lanes<lane_contact_slots>(batch,
                                                          [this](const auto& c, auto out, auto* history) __attribute__((always_inline)) { this->template contact<options>(c, out, history); });
  }

  // delta_p (m) = lambda (delta_max - delta_0)+, with delta_0 = kappa_0 R*^(1/3) (0 without
  // cohesion). The history keeps delta_p itself (0 until the contact is pressed past delta_0), from
  // which delta_max = delta_0 + delta_p / lambda: a new maximum is delta_n - delta_p / lambda > delta_0,
  // tested cubed, so the cube root of R* is taken only while the contact is being loaded further.
  [[nodiscard]] double plastic_overlap(double overlap, double effective_radius, double& plastic) const noexcept {
    const double beyond_peak = overlap - plastic * inverse_plasticity_ratio_;  // delta_n - (delta_max - delta_0): > delta_0 on loading
    if (!(beyond_peak > 0.0)) return plastic;
    if (!cohesive_) return plastic = plasticity_ratio_ * overlap;  // delta_0 = 0
    const double k0 = zero_force_overlap_per_cbrt_radius_;
    if (beyond_peak * beyond_peak * beyond_peak > k0 * k0 * k0 * effective_radius)
      plastic = plasticity_ratio_ * (overlap - k0 * std::cbrt(effective_radius));
    return plastic;
  }

  // No elastic contact (the elastic overlap is at or below delta_c, or 0 without cohesion):
  // forget the contact's springs, keep the plastic offset while the surfaces still overlap more
  // than where the elastic contact ends geometrically (delta_c, or 0), and let only the bridge act.
  template <unsigned options>
  void end_contact([[maybe_unused]] double overlap, [[maybe_unused]] double effective_radius, [[maybe_unused]] double pull,
                   [[maybe_unused]] const double* n, double* history, [[maybe_unused]] plugin::ContactResult out) const noexcept {
    constexpr bool plastic = (options & plastic_option) != 0U, wet = (options & bridge_option) != 0U;
    for (std::size_t k = 0; k < contact_slots_; ++k) history[k] = 0.0;
    if constexpr (plastic) {
      const bool apart = cohesive_ ? !(overlap * overlap * overlap > -critical_gap_cubed_per_radius_ * effective_radius) : !(overlap > 0.0);
      if (apart) history[plastic_slot_] = 0.0;
    }
    if constexpr (wet) {
      for (int k = 0; k < 3; ++k) out.force[k] = -pull * n[k];
    }
  }

  double youngs_{};                         // E* (Pa)
  double shear_{};                          // G* (Pa)
  double damping_factor_{};                 // 2 sqrt(5/6) beta (<= 0)
  double sqrt_2_youngs_{};                  // sqrt(2 E*) (Pa^(1/2))
  double sqrt_8_shear_{};                   // sqrt(8 G*) (Pa^(1/2))
  double friction_{};                       // mu_s
  double rolling_friction_{};               // mu_r
  bool cohesive_{};                         // gamma > 0
  double adhesion_{};                       // c = sqrt(4 pi gamma / E*) (m^(1/2))
  double two_thirds_youngs_{};              // 2/3 E* (Pa)
  double double_pull_off_per_radius_{};     // 2 F_pullout / R* = -3 pi gamma (N/m)
  double critical_gap_per_cbrt_radius_{};   // kappa = -delta_c / R*^(1/3) (m^(2/3))
  double critical_gap_cubed_per_radius_{};  // kappa^3 (m^2)
  double zero_force_overlap_per_cbrt_radius_{};  // kappa_0 = delta_0 / R*^(1/3) (m^(2/3))
  double plasticity_ratio_{};               // lambda (-), 0: elastic
  double inverse_plasticity_ratio_{};       // 1 / lambda (-), 0 when lambda = 0
  plugin::RollingParameters rolling_{};
  plugin::RollingInertia rolling_inertia_{};
  plugin::LiquidBridge bridge_{};
  plugin::LiquidBridgeLaw bridge_law_{};
  std::size_t history_slots_ = 4;
  std::size_t contact_slots_ = 4;  // the prefix cleared when the elastic contact ends
  std::size_t rolling_slot_ = 0;   // first of the 3 rolling-spring slots (epsd only)
  std::size_t plastic_slot_ = 0;   // delta_p (plasticity only)
  std::size_t bridge_slot_ = 0;    // the bridge state (liquid bridge only)
};

}  // namespace tilth::plugins
