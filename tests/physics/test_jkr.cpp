// SPDX-License-Identifier: MIT
// Verification of the jkr contact model (physics.md, "Hertz–Mindlin with JKR cohesion" and
// verification case 5): the worked numbers, gamma = 0 against hertz_mindlin, the force across
// the gap and its end at delta_c, the zero-force overlap, the contact-radius iteration, the
// Coulomb load under cohesion, and two whole-engine cases (a sphere resting on a plane, two
// stuck spheres pulled apart).
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "../../plugins/jkr/jkr.hpp"
#include "support/contact_probe.hpp"
#include "tilth/error.hpp"
#include "tilth/shapes.hpp"
#include "tilth/simulation.hpp"

namespace {

using tilth::Vec3;
using std::numbers::pi;
namespace jkr = tilth::plugins;

// Seed material and sizes of physics.md's worked numbers.
const tilth::abi::MaterialProperties soil{2610.0, 1.15e7, 0.41};
constexpr double seed_radius = 1.5e-3;              // m
constexpr double seed_r_star = 0.5 * seed_radius;  // two equal spheres
constexpr double seed_gamma = 0.4;                  // J/m^2
const double seed_youngs = tilth::plugin::effective_youngs_modulus(soil, soil);
const double seed_mass = soil.density * 4.0 / 3.0 * pi * seed_radius * seed_radius * seed_radius;

tilth::Parameters jkr_parameters(double restitution, double friction, double rolling_friction, double surface_energy) {
  tilth::Parameters p;
  p.set("restitution", restitution).set("friction", friction).set("rolling_friction", rolling_friction).set("surface_energy", surface_energy);
  return p;
}

// A printed number's own precision: half a unit in its last printed digit.
void check_printed(double computed, double printed, double last_digit, const char* what) {
  INFO(what << ": computed " << fmt::format("{:.6e}", computed) << ", physics.md prints " << printed);
  CHECK(std::abs(computed - printed) <= 0.5 * last_digit * (1.0 + 1e-9));
}

// The stable root of delta = a^2/R - c sqrt(a), by bisection in long double: independent of the
// plugin's iteration.
long double reference_contact_radius(long double delta, long double r_star, long double youngs, long double gamma) {
  const long double c = std::sqrt(4.0L * std::numbers::pi_v<long double> * gamma / youngs);
  auto residual = [&](long double s) { return s * s * s * s / r_star - c * s - delta; };
  long double low = std::cbrt(c * r_star / 4.0L);  // s_m: the residual increases above it
  long double high = 2.0L * low + std::sqrt(std::sqrt(std::abs(delta) * r_star));
  while (residual(high) < 0.0L) high *= 2.0L;
  for (int k = 0; k < 200; ++k) {
    const long double middle = 0.5L * (low + high);
    (residual(middle) < 0.0L ? low : high) = middle;
  }
  const long double s = 0.5L * (low + high);
  return s * s;
}

// F_JKR(a) in the printed form, in long double.
long double reference_force(long double a, long double r_star, long double youngs, long double gamma) {
  return -4.0L * std::sqrt(std::numbers::pi_v<long double> * gamma * youngs) * std::pow(a, 1.5L) +
         4.0L * youngs * a * a * a / (3.0L * r_star);
}

}  // namespace

TEST_SUITE("jkr") {
  TEST_CASE("the worked numbers of physics.md are reproduced") {
    check_printed(seed_youngs, 1.949e7, 1e4, "E*");
    const double a_c = jkr::jkr_critical_contact_radius(seed_r_star, seed_youngs, seed_gamma);
    const double delta_c = jkr::jkr_critical_overlap(seed_r_star, seed_youngs, seed_gamma);
    const double pull_off = jkr::jkr_pull_off_force(seed_r_star, seed_gamma);
    const double a_0 = jkr::jkr_zero_force_contact_radius(seed_r_star, seed_youngs, seed_gamma);
    const double delta_0 = jkr::jkr_overlap(a_0, seed_r_star, seed_youngs, seed_gamma);
    const double weight = seed_mass * 9.81;
    check_printed(a_c, 1.913e-5, 1e-8, "a_c");
    check_printed(delta_c, -1.733e-6, 1e-9, "delta_c");
    check_printed(pull_off, -1.414e-3, 1e-6, "F_pullout");
    check_printed(a_0, 6.885e-5, 1e-8, "a_0");
    check_printed(delta_0, 2.107e-6, 1e-9, "zero-force overlap");
    check_printed(weight, 3.62e-4, 1e-6, "m g");
    check_printed(std::abs(pull_off) / weight, 3.9, 0.1, "Bond number");
    MESSAGE(fmt::format("a_c = {:.6e} m, delta_c = {:.6e} m, F_pullout = {:.6e} N, a_0 = {:.6e} m, delta_0 = {:+.6e} m", a_c,
                        delta_c, pull_off, a_0, delta_0));

    // The identities behind them: F_JKR(a_c) = F_pullout, F_JKR(a_0) = 0, and the plugin's
    // iteration returns a_0 at the zero-force overlap.
    CHECK(std::abs(jkr::jkr_normal_force(a_c, seed_r_star, seed_youngs, seed_gamma) - pull_off) <= 1e-13 * std::abs(pull_off));
    CHECK(std::abs(jkr::jkr_normal_force(a_0, seed_r_star, seed_youngs, seed_gamma)) <= 1e-13 * std::abs(pull_off));
    CHECK(std::abs(jkr::jkr_contact_radius(delta_0, seed_r_star, seed_youngs, seed_gamma, 0.0) - a_0) <= 1e-13 * a_0);
  }

  TEST_CASE("on the stable branch the force at delta_c is F(a_2), and its minimum is -3 pi gamma R*") {
    // physics.md states F(delta_c) = F_pullout, which holds for the root a = a_c; but a_c lies on
    // the unstable side (below a_m, where d delta/da = 0). The stable root at delta_c is a_2,
    // and the force has its minimum on the way there. These are the equations' own numbers.
    const double delta_c = jkr::jkr_critical_overlap(seed_r_star, seed_youngs, seed_gamma);
    const double a_c = jkr::jkr_critical_contact_radius(seed_r_star, seed_youngs, seed_gamma);
    const double a_m = std::cbrt(pi * seed_gamma * seed_r_star * seed_r_star / (4.0 * seed_youngs));
    const double scale = pi * seed_gamma * seed_r_star;
    CHECK(a_c < a_m);
    const double a_2 = jkr::jkr_contact_radius(delta_c * (1.0 - 1e-12), seed_r_star, seed_youngs, seed_gamma, 0.0);
    CHECK(a_2 > a_m);
    CHECK(a_2 == doctest::Approx(1.0838 * a_m).epsilon(1e-4));
    CHECK(jkr::jkr_normal_force(a_2, seed_r_star, seed_youngs, seed_gamma) / scale == doctest::Approx(-1.83218).epsilon(1e-5));
    const double a_minimum = std::pow(1.5 * seed_r_star * std::sqrt(pi * seed_gamma / seed_youngs), 2.0 / 3.0);
    CHECK(jkr::jkr_normal_force(a_minimum, seed_r_star, seed_youngs, seed_gamma) / scale == doctest::Approx(-3.0).epsilon(1e-12));
    CHECK(jkr::jkr_overlap(a_minimum, seed_r_star, seed_youngs, seed_gamma) / delta_c == doctest::Approx(0.48242).epsilon(1e-4));
  }

  TEST_CASE("gamma = 0 agrees with hertz_mindlin on random states over several steps") {
    auto host = tilth::testing::build_tree_plugins();
    std::mt19937_64 random(20240611);
    auto uniform = [&](double low, double high) { return std::uniform_real_distribution<double>(low, high)(random); };
    auto log_uniform = [&](double low, double high) { return std::exp(uniform(std::log(low), std::log(high))); };
    auto direction = [&] {
      Vec3 v;
      do v = Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      while (v.norm() < 0.1 || v.norm() > 1.0);
      return Vec3(v.normalized());
    };
    double worst = 0.0;
    int contacts = 0, slipping = 0;
    for (int sequence = 0; sequence < 200; ++sequence) {
      const tilth::abi::MaterialProperties mi{uniform(1000, 8000), log_uniform(1e6, 1e11), uniform(0.1, 0.49)};
      const tilth::abi::MaterialProperties mj{uniform(1000, 8000), log_uniform(1e6, 1e11), uniform(0.1, 0.49)};
      const double restitution = uniform(0.05, 1.0), friction = uniform(0.0, 1.0);
      const double rolling = sequence % 3 == 0 ? 0.0 : uniform(0.0, 0.3);
      tilth::Parameters hm_parameters;
      hm_parameters.set("restitution", restitution).set("friction", friction).set("rolling_friction", rolling);
      tilth::testing::ContactProbe hertz(*host, "hertz_mindlin", mi, mj, hm_parameters);
      tilth::testing::ContactProbe cohesionless(*host, "jkr", mi, mj, jkr_parameters(restitution, friction, rolling, 0.0));
      CHECK(cohesionless.model().interaction_range(1e-3) == 0.0);
      const bool wall = sequence % 5 == 0;
      const double ri = log_uniform(2e-4, 5e-3), rj = wall ? 0.0 : log_uniform(2e-4, 5e-3);
      const double mass_i = mi.density * 4.0 / 3.0 * pi * ri * ri * ri;
      const double mass_j = wall ? 0.0 : mj.density * 4.0 / 3.0 * pi * rj * rj * rj;
      const double dt = log_uniform(1e-7, 2e-5);
      Vec3 normal = direction();
      for (int step = 0; step < 8; ++step) {
        // An overlap that now and then opens a gap, so that history is also forgotten.
        const double overlap = uniform(-0.1, 1.0) * 1e-2 * std::min(ri, wall ? ri : rj);
        normal = (normal + 0.05 * direction()).normalized();
        const Vec3 velocity = uniform(0.0, 1.0) * direction(), omega_i = uniform(0, 50) * direction(), omega_j = uniform(0, 50) * direction();
        const auto a = hertz.evaluate(overlap, normal, velocity, omega_i, omega_j, ri, rj, mass_i, mass_j, dt);
        const auto b = cohesionless.evaluate(overlap, normal, velocity, omega_i, omega_j, ri, rj, mass_i, mass_j, dt);
        const double force_scale = a.force.norm() + 1e-300, torque_scale = a.torque_i.norm() + a.torque_j.norm() + 1e-300;
        double history_scale = 1e-300;
        for (int k = 0; k < 3; ++k) history_scale = std::max(history_scale, std::abs(hertz.history()[k]));
        double difference = std::max({(a.force - b.force).norm() / force_scale, (a.torque_i - b.torque_i).norm() / torque_scale,
                                      (a.torque_j - b.torque_j).norm() / torque_scale});
        for (int k = 0; k < 3; ++k)
          difference = std::max(difference, std::abs(hertz.history()[k] - cohesionless.history()[k]) / history_scale);
        worst = std::max(worst, difference);
        if (overlap > 0.0) {
          ++contacts;
          // Its contact radius is Hertz's.
          const double r_star = wall ? ri : ri * rj / (ri + rj);
          CHECK(cohesionless.history()[3] == doctest::Approx(std::sqrt(std::sqrt(r_star * overlap))).epsilon(1e-15));  // sqrt(a)
          const Vec3 tangential = a.force - a.force.dot(normal) * normal;
          slipping += tangential.norm() >= 0.999999 * friction * 4.0 / 3.0 * tilth::plugin::effective_youngs_modulus(mi, mj) *
                                                  std::sqrt(r_star) * std::pow(overlap, 1.5) ? 1 : 0;
        }
      }
    }
    MESSAGE(fmt::format("gamma = 0 vs hertz_mindlin: {} contacts ({} slipping), largest relative difference {:.3g}", contacts, slipping,
                        worst));
    CHECK(contacts > 1000);
    CHECK(slipping > 50);  // the Coulomb branch is exercised too
    CHECK(worst <= 1e-14);
  }

  TEST_CASE("the force acts across the gap down to delta_c and is zero beyond") {
    auto host = tilth::testing::build_tree_plugins();
    tilth::testing::ContactProbe probe(*host, "jkr", soil, soil, jkr_parameters(0.522, 0.6, 0.0, seed_gamma));
    const double delta_c = jkr::jkr_critical_overlap(seed_r_star, seed_youngs, seed_gamma);
    auto normal_force = [&](double overlap) {
      return probe.evaluate(overlap, Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), seed_radius, seed_radius, seed_mass,
                            seed_mass, 1e-6)
          .force.z();
    };
    // The core searches |delta_c| beyond touching.
    CHECK(probe.model().interaction_range(seed_r_star) == doctest::Approx(-delta_c).epsilon(1e-14));
    for (double r_star : {1e-4, 1e-3, 2e-2})
      CHECK(probe.model().interaction_range(r_star) ==
            doctest::Approx(-jkr::jkr_critical_overlap(r_star, seed_youngs, seed_gamma)).epsilon(1e-13));

    // Just inside delta_c: the stable-branch force, a solution of the overlap relation.
    const double inside = delta_c * (1.0 - 1e-9);
    const double f_inside = normal_force(inside);
    const double a = probe.history()[3] * probe.history()[3];  // the history keeps sqrt(a)
    CHECK(f_inside < 0.0);
    CHECK(std::abs(jkr::jkr_overlap(a, seed_r_star, seed_youngs, seed_gamma) - inside) <= 1e-12 * std::abs(delta_c));
    const long double expected = reference_force(reference_contact_radius(inside, seed_r_star, seed_youngs, seed_gamma), seed_r_star,
                                                 seed_youngs, seed_gamma);
    CHECK(std::abs(f_inside - static_cast<double>(expected)) <= 1e-12 * std::abs(f_inside));
    // F_pullout is the force at the root a_c (verification case 5 as an identity of the equations).
    CHECK(jkr::jkr_normal_force(jkr::jkr_critical_contact_radius(seed_r_star, seed_youngs, seed_gamma), seed_r_star, seed_youngs,
                                seed_gamma) == doctest::Approx(-1.5 * pi * seed_gamma * seed_r_star).epsilon(1e-13));

    // Just beyond: nothing, and the contact is forgotten.
    CHECK(normal_force(delta_c * (1.0 + 1e-9)) == 0.0);
    for (double h : probe.history()) CHECK(h == 0.0);
    CHECK(normal_force(3.0 * delta_c) == 0.0);

    // Quasi-static unloading from compression carries history; force only above delta_c.
    double most_tensile = 0.0;
    int with_force = 0;
    for (int k = 0; k <= 4000; ++k) {
      const double overlap = 4e-6 + (1.2 * delta_c - 4e-6) * k / 4000.0;
      const double f = normal_force(overlap);
      CHECK((f != 0.0) == (overlap > delta_c));
      with_force += f != 0.0 ? 1 : 0;
      most_tensile = std::min(most_tensile, f);
    }
    CHECK(with_force > 3000);
    CHECK(most_tensile / (pi * seed_gamma * seed_r_star) == doctest::Approx(-3.0).epsilon(1e-5));
  }

  TEST_CASE("the force is zero at the zero-force overlap a_0") {
    auto host = tilth::testing::build_tree_plugins();
    tilth::testing::ContactProbe probe(*host, "jkr", soil, soil, jkr_parameters(0.522, 0.6, 0.0, seed_gamma));
    const double a_0 = jkr::jkr_zero_force_contact_radius(seed_r_star, seed_youngs, seed_gamma);
    const double delta_0 = jkr::jkr_overlap(a_0, seed_r_star, seed_youngs, seed_gamma);
    auto force = [&](double overlap) {
      return probe.evaluate(overlap, Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), seed_radius, seed_radius, seed_mass,
                            seed_mass, 1e-6).force.z();
    };
    const double scale = pi * seed_gamma * seed_r_star;
    CHECK(std::abs(force(delta_0)) <= 1e-12 * scale);
    CHECK(probe.history()[3] * probe.history()[3] == doctest::Approx(a_0).epsilon(1e-13));
    CHECK(force(delta_0 * (1.0 + 1e-6)) > 0.0);
    CHECK(force(delta_0 * (1.0 - 1e-6)) < 0.0);
  }

  TEST_CASE("the contact radius converges in at most 4 iterations from the previous step") {
    const double delta_c = jkr::jkr_critical_overlap(seed_r_star, seed_youngs, seed_gamma);
    const double rayleigh = pi * seed_radius * std::sqrt(soil.density / soil.shear_modulus) / (0.1631 * soil.poisson_ratio + 0.8766);
    const double m_star = 0.5 * seed_mass;
    auto accurate = [&](double a, double overlap) {
      const long double exact = reference_contact_radius(overlap, seed_r_star, seed_youngs, seed_gamma);
      return std::abs(a - static_cast<double>(exact)) <= 1e-13 * a;
    };
    struct Tally {
      int worst = 0;
      long total = 0, count = 0;
      void add(int iterations) { worst = std::max(worst, iterations), total += iterations, ++count; }
      [[nodiscard]] double mean() const { return static_cast<double>(total) / static_cast<double>(count); }
    } collisions, cycles, first_touch;
    // Head-on collisions that start in the gap, at the paper's impact speeds and beyond, at the
    // paper's step 0.19 T_R (the fewest steps per contact) and at 0.02 T_R: relative coordinate,
    // velocity Verlet, undamped (the largest excursion).
    for (double fraction : {0.19, 0.02}) {
      const double dt = fraction * rayleigh;
      for (double speed : {0.01, 0.05, 0.2, 0.5, 1.0, 1.7, 3.0}) {
        double overlap = delta_c * (1.0 - 1e-3), rate = speed, a = 0.0;
        int iterations = 0, steps = 0;
        auto force = [&] {
          a = jkr::jkr_contact_radius(overlap, seed_r_star, seed_youngs, seed_gamma, a, &iterations);
          CHECK(accurate(a, overlap));
          return jkr::jkr_normal_force(a, seed_r_star, seed_youngs, seed_gamma);
        };
        double f = force();
        first_touch.add(iterations);
        while (steps < 100000) {
          rate -= 0.5 * dt * f / m_star;
          overlap += dt * rate;
          if (overlap <= delta_c) break;
          f = force();
          rate -= 0.5 * dt * f / m_star;
          collisions.add(iterations);
          ++steps;
        }
        CHECK(steps > 8);
        CHECK(overlap <= delta_c);  // it came apart again
      }
    }
    // Load-unload cycles from delta_c into compression and back, in 20 to 2000 steps.
    for (int steps : {20, 50, 200, 2000}) {
      double a = 0.0;
      int iterations = 0;
      for (int k = 0; k <= steps; ++k) {
        const double overlap = delta_c * (1.0 - 1e-3) + (5e-5 - delta_c) * std::sin(pi * k / steps);
        a = jkr::jkr_contact_radius(overlap, seed_r_star, seed_youngs, seed_gamma, a, &iterations);
        CHECK(accurate(a, overlap));
        (k == 0 ? first_touch : cycles).add(iterations);
      }
    }
    // First touch anywhere from delta_c to deep compression.
    for (double overlap = delta_c * (1.0 - 1e-12); overlap < 1e-2; overlap = overlap < 0.0 ? overlap + 2e-8 : 1.2 * overlap + 1e-9) {
      int iterations = 0;
      const double a = jkr::jkr_contact_radius(overlap, seed_r_star, seed_youngs, seed_gamma, 0.0, &iterations);
      CHECK(accurate(a, overlap));
      first_touch.add(iterations);
    }
    MESSAGE(fmt::format("contact radius iterations from the previous step: collisions at most {} (mean {:.2f} over {}), load cycles "
                        "at most {} (mean {:.2f} over {}); from first touch at most {} (mean {:.2f} over {})",
                        collisions.worst, collisions.mean(), collisions.count, cycles.worst, cycles.mean(), cycles.count,
                        first_touch.worst, first_touch.mean(), first_touch.count));
    CHECK(collisions.worst <= 4);
    CHECK(cycles.worst <= 4);
    CHECK(first_touch.worst <= 4);
  }

  TEST_CASE("the contact-radius iteration converges from any start") {
    const double delta_c = jkr::jkr_critical_overlap(seed_r_star, seed_youngs, seed_gamma);
    const double a_m = std::cbrt(pi * seed_gamma * seed_r_star * seed_r_star / (4.0 * seed_youngs));
    int worst = 0;
    for (double overlap : {delta_c * (1.0 - 1e-12), 0.9 * delta_c, 0.0, 2e-6, 1e-5, 1e-3, 1e-1}) {
      const double exact = static_cast<double>(reference_contact_radius(overlap, seed_r_star, seed_youngs, seed_gamma));
      for (double guess : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e-300,
                           0.5 * a_m, 0.99 * a_m, 1.001 * a_m, 0.5 * exact, exact, 2.0 * exact, 1e3 * exact, 1e30, 1e200}) {
        int iterations = 0;
        const double a = jkr::jkr_contact_radius(overlap, seed_r_star, seed_youngs, seed_gamma, guess, &iterations);
        INFO("overlap " << overlap << ", guess " << guess);
        CHECK(std::abs(a - exact) <= 2e-13 * exact);
        CHECK(iterations < jkr::jkr_max_iterations);
        worst = std::max(worst, iterations);
      }
    }
    MESSAGE(fmt::format("worst case over bad starts: {} iterations", worst));
    // gamma = 0 is Hertz, without iterating.
    int iterations = -1;
    CHECK(jkr::jkr_contact_radius(1e-6, seed_r_star, seed_youngs, 0.0, 0.0, &iterations) == std::sqrt(seed_r_star * 1e-6));
    CHECK(iterations == 0);
  }

  TEST_CASE("the contact-radius iteration on four contacts at once gives the roots of one at a time, bit for bit") {
    // Every lane's start either follows the usual path (history close to the root: one to three
    // steps in lanes) or leaves it (no history, far off, on the unstable side, NaN), in every
    // mix, with lanes switched off among them.
    const double delta_c = jkr::jkr_critical_overlap(seed_r_star, seed_youngs, seed_gamma);
    const double q = jkr::jkr_adhesion_coefficient(seed_youngs, seed_gamma) * seed_r_star;
    std::vector<std::pair<double, double>> cases;  // (p, start s)
    for (double overlap : {delta_c * (1.0 - 1e-12), 0.9 * delta_c, 0.3 * delta_c, 0.0, 2e-7, 2e-6, 1e-5, 1e-3}) {
      const double exact = jkr::jkr_contact_radius(overlap, seed_r_star, seed_youngs, seed_gamma, 0.0);
      for (double guess : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), 1e-300, 0.5 * exact, exact, exact * (1.0 + 1e-9),
                           exact * (1.0 - 1e-7), exact * (1.0 + 1e-5), exact * (1.0 - 1e-4), exact * (1.0 + 1e-3), exact * 0.97,
                           exact * 1.2, 2.0 * exact, 1e3 * exact})
        cases.emplace_back(seed_r_star * overlap, std::sqrt(guess));
    }
    std::mt19937_64 random(2027);
    std::uniform_int_distribution<std::size_t> pick(0, cases.size() - 1);
    int mismatches = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      tilth::plugin::Lanes p{}, start{};
      tilth::plugin::LaneMask wanted{};
      for (std::size_t l = 0; l < tilth::plugin::lane_count; ++l) {
        const auto& [p_l, s_l] = cases[pick(random)];
        p[l] = p_l, start[l] = s_l, wanted[l] = (trial + l) % 7 == 0 ? 0 : -1;
      }
      const tilth::plugin::Lanes q_lanes = tilth::plugin::splat<tilth::plugin::Lanes>(q);
      const tilth::plugin::Lanes roots = jkr::jkr_detail::stable_root_in_lanes(p, q_lanes, start, wanted);
      for (std::size_t l = 0; l < tilth::plugin::lane_count; ++l) {
        const double expected = wanted[l] != 0 ? jkr::jkr_detail::stable_root(p[l], q, start[l], nullptr) : 0.0;
        if (std::bit_cast<std::uint64_t>(roots[l]) != std::bit_cast<std::uint64_t>(expected)) {
          ++mismatches;
          INFO("p " << p[l] << ", start " << start[l] << ": lanes " << roots[l] << ", one at a time " << expected);
          CHECK(false);
        }
      }
    }
    CHECK(mismatches == 0);
  }

  TEST_CASE("the Coulomb limit uses |F_JKR + 2 F_pullout| when the contact is cohesive") {
    auto host = tilth::testing::build_tree_plugins();
    const double friction = 0.5;
    tilth::testing::ContactProbe probe(*host, "jkr", soil, soil, jkr_parameters(0.522, friction, 0.0, seed_gamma));
    const double pull_off = jkr::jkr_pull_off_force(seed_r_star, seed_gamma);
    // A spring stretched far beyond the limit, no velocity: the contact slides.
    auto tangential = [&](double overlap, double& f_jkr) {
      auto& h = probe.history();
      std::fill(h.begin(), h.end(), 0.0);
      h[0] = 1e-4;
      const auto out = probe.evaluate(overlap, Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), seed_radius, seed_radius,
                                      seed_mass, seed_mass, 1e-6);
      f_jkr = out.force.z();  // no normal velocity: the normal force is F_JKR
      const double contact_radius = h[3] * h[3];  // the history keeps sqrt(a)
      CHECK(std::abs(jkr::jkr_normal_force(contact_radius, seed_r_star, seed_youngs, seed_gamma) - f_jkr) <= 1e-12 * std::abs(pull_off));
      // The spring is truncated to the limit.
      const double s_t = 8.0 * tilth::plugin::effective_shear_modulus(soil, soil) * contact_radius;
      CHECK(std::abs(h[0]) * s_t == doctest::Approx(std::abs(out.force.x())).epsilon(1e-12));
      return std::hypot(out.force.x(), out.force.y());
    };
    double f_jkr = 0.0;
    for (double overlap : {0.5 * jkr::jkr_critical_overlap(seed_r_star, seed_youngs, seed_gamma), 0.0, 1e-6}) {
      const double f_t = tangential(overlap, f_jkr);
      INFO("overlap " << overlap << ", F_JKR " << f_jkr);
      REQUIRE(f_jkr < 0.0);
      CHECK(f_t == doctest::Approx(friction * std::abs(f_jkr + 2.0 * pull_off)).epsilon(1e-12));
      CHECK(f_t == doctest::Approx(friction * (std::abs(f_jkr) + 3.0 * pi * seed_gamma * seed_r_star)).epsilon(1e-12));
    }
    // Compressive: the ordinary limit mu F_JKR.
    const double f_t = tangential(2e-5, f_jkr);
    REQUIRE(f_jkr > 0.0);
    CHECK(f_t == doctest::Approx(friction * f_jkr).epsilon(1e-12));
  }

  TEST_CASE("rolling torque uses the magnitude of F_JKR") {
    auto host = tilth::testing::build_tree_plugins();
    const double rolling = 0.1;
    tilth::testing::ContactProbe probe(*host, "jkr", soil, soil, jkr_parameters(0.522, 0.6, rolling, seed_gamma));
    const Vec3 omega_i(0.0, 3.0, 0.0), omega_j(-1.0, 0.0, 0.0);
    const auto out = probe.evaluate(0.0, Vec3::UnitZ(), Vec3::Zero(), omega_i, omega_j, seed_radius, seed_radius, seed_mass, seed_mass, 1e-6);
    const double f_jkr = out.force.z();
    REQUIRE(f_jkr < 0.0);
    CHECK((out.torque_i - (-rolling * std::abs(f_jkr) * seed_radius * Vec3::UnitY())).norm() <= 1e-15 * std::abs(f_jkr) * seed_radius);
    CHECK((out.torque_j - (rolling * std::abs(f_jkr) * seed_radius * Vec3::UnitX())).norm() <= 1e-15 * std::abs(f_jkr) * seed_radius);
    // Against a wall (radius_j = 0) the wall gets no rolling torque.
    const auto wall = probe.evaluate(0.0, Vec3::UnitZ(), Vec3::Zero(), omega_i, omega_j, seed_radius, 0.0, seed_mass, 0.0, 1e-6);
    CHECK(wall.torque_i.norm() > 0.0);
    CHECK(wall.torque_j.norm() == 0.0);
  }

  TEST_CASE("parameters are checked") {
    auto host = tilth::testing::build_tree_plugins();
    auto create = [&](const tilth::Parameters& p) { return host->create_contact_model("jkr", {soil, soil, p.view()}); };
    CHECK(create(jkr_parameters(0.5, 0.5, 0.0, 0.4))->history_slots() == 4);
    tilth::Parameters missing;
    missing.set("restitution", 0.5).set("friction", 0.5);
    CHECK_THROWS_WITH_AS(create(missing), doctest::Contains("surface_energy"), tilth::Error);
    CHECK_THROWS_WITH_AS(create(jkr_parameters(0.5, 0.5, 0.0, -0.1)), doctest::Contains("surface_energy"), tilth::Error);
    CHECK_THROWS_AS(create(jkr_parameters(0.0, 0.5, 0.0, 0.4)), tilth::Error);  // restitution must be positive
    tilth::Parameters unknown = jkr_parameters(0.5, 0.5, 0.0, 0.4);
    unknown.set("cohesion", 1.0);
    CHECK_THROWS_WITH_AS(create(unknown), doctest::Contains("cohesion"), tilth::Error);
  }

  TEST_CASE("a sphere resting on a plane settles where F_JKR balances its weight") {
    auto host = tilth::testing::build_tree_plugins();
    tilth::Simulation simulation(host);
    const auto material = simulation.add_material({"soil", soil.density, soil.shear_modulus, soil.poisson_ratio});
    simulation.set_interaction(material, material, "jkr", jkr_parameters(0.3, 0.5, 0.0, seed_gamma));
    tilth::GeometryBody floor;
    floor.name = "floor";
    floor.shape = tilth::make_plane();
    floor.material = material;
    simulation.add_geometry(floor);
    const std::size_t k = simulation.add_particle(Vec3(0.0, 0.0, seed_radius), seed_radius, material);  // touching, at rest
    simulation.settings().gravity = Vec3(0.0, 0.0, -9.81);
    tilth::StopConditions stop;
    stop.end_time = 0.03;
    simulation.run(stop);

    // R* = R against a wall; F_JKR(a) = m g on the stable branch, then delta(a).
    const long double weight = static_cast<long double>(simulation.particles().mass[k]) * 9.81L;
    const long double r_star = seed_radius;
    long double low = jkr::jkr_zero_force_contact_radius(seed_radius, seed_youngs, seed_gamma), high = 2.0L * low;
    for (int i = 0; i < 200; ++i) {
      const long double middle = 0.5L * (low + high);
      (reference_force(middle, r_star, seed_youngs, seed_gamma) < weight ? low : high) = middle;
    }
    const long double a = 0.5L * (low + high);
    const double expected = static_cast<double>(a * a / r_star - std::sqrt(4.0L * std::numbers::pi_v<long double> * seed_gamma * a / seed_youngs));
    const double settled = seed_radius - simulation.particles().position[k].z();
    MESSAGE(fmt::format("sphere on plane: settled overlap {:.6e} m, JKR balance {:.6e} m, relative error {:.2e}", settled, expected,
                        std::abs(settled - expected) / expected));
    CHECK(simulation.particles().velocity[k].norm() < 1e-6);
    CHECK(std::abs(settled - expected) <= 1e-3 * expected);
    // Not the Hertz balance: cohesion pulls it in further.
    const double hertz = std::cbrt(std::pow(static_cast<double>(weight) / (4.0 / 3.0 * seed_youngs * std::sqrt(seed_radius)), 2.0));
    CHECK(settled > 2.0 * hertz);
  }

  TEST_CASE("two stuck spheres pulled apart slowly through the engine") {
    auto host = tilth::testing::build_tree_plugins();
    tilth::Simulation simulation(host);
    const auto material = simulation.add_material({"soil", soil.density, soil.shear_modulus, soil.poisson_ratio});
    simulation.set_interaction(material, material, "jkr", jkr_parameters(0.5, 0.5, 0.0, seed_gamma));
    simulation.settings().gravity = Vec3::Zero();
    const double a_0 = jkr::jkr_zero_force_contact_radius(seed_r_star, seed_youngs, seed_gamma);
    const double delta_0 = jkr::jkr_overlap(a_0, seed_r_star, seed_youngs, seed_gamma);  // stuck: resting at zero force
    const double delta_c = jkr::jkr_critical_overlap(seed_r_star, seed_youngs, seed_gamma);
    const double speed = 2e-5;  // m/s: damping adds under 0.1 % of the force
    const std::size_t fixed = simulation.add_particle(Vec3::Zero(), seed_radius, material);
    const std::size_t pulled = simulation.add_particle(Vec3(2.0 * seed_radius - delta_0, 0.0, 0.0), seed_radius, material);
    auto& particles = simulation.particles();
    for (std::size_t k : {fixed, pulled}) particles.flags[k] = tilth::particle_fixed_translation | tilth::particle_fixed_rotation;
    particles.velocity[pulled] = Vec3(speed, 0.0, 0.0);

    double most_tensile = 0.0, last_tensile = 0.0, last_overlap_with_force = 0.0, first_overlap_without = 0.0;
    double gap_force = 0.0, action_reaction = 0.0;
    bool separated = false;
    while (!separated && simulation.step_count() < 100000) {
      simulation.step();
      const double overlap = 2.0 * seed_radius - (particles.position[pulled] - particles.position[fixed]).norm();
      const double tension = -particles.force[pulled].x();  // pulled back towards the fixed sphere
      action_reaction = std::max(action_reaction, (particles.force[pulled] + particles.force[fixed]).norm());
      if (tension != 0.0) {
        most_tensile = std::max(most_tensile, tension);
        last_tensile = tension;
        last_overlap_with_force = overlap;
        if (std::abs(overlap - 0.5 * delta_c) < speed * simulation.time_step()) gap_force = tension;
      } else if (overlap < 0.0) {
        first_overlap_without = overlap;
        separated = true;
      }
    }
    REQUIRE(separated);
    const double scale = pi * seed_gamma * seed_r_star;
    MESSAGE(fmt::format("pull-off: largest tension {:.6e} N = {:.5f} pi gamma R* ({:+.3f} % from 3 pi gamma R*, {:+.1f} % from "
                        "3/2 pi gamma R*), tension at separation {:.5f} pi gamma R*, separated between {:.6e} and {:.6e} m "
                        "(delta_c {:.6e} m), {} steps",
                        most_tensile, most_tensile / scale, 100.0 * (most_tensile / (3.0 * scale) - 1.0),
                        100.0 * (most_tensile / (1.5 * scale) - 1.0), last_tensile / scale, last_overlap_with_force,
                        first_overlap_without, delta_c, simulation.step_count()));
    CHECK(action_reaction <= 1e-15);  // N, Newton's third law
    // The core searched the gap: the spheres pulled on each other while apart.
    CHECK(gap_force > 0.0);
    // physics.md's equations give a largest tension of 3 pi gamma R* (= 2 |F_pullout|, reached in
    // the gap), and a tension of 1.832 pi gamma R* when the contact lets go at delta_c.
    CHECK(most_tensile == doctest::Approx(3.0 * scale).epsilon(0.01));
    CHECK(last_tensile == doctest::Approx(1.83218 * scale).epsilon(0.01));
    CHECK(last_overlap_with_force > delta_c);
    CHECK(first_overlap_without <= delta_c);
    CHECK(last_overlap_with_force - first_overlap_without <= 1.01 * speed * simulation.time_step());
  }
}
