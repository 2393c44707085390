// SPDX-License-Identifier: MIT
// The elastic-plastic spring-dashpot rolling resistance (rolling_model = "epsd", model type C of
// Ai, Chen, Rotter & Ooi, Powder Technol. 206 (2011) 269) in hertz_mindlin and jkr: one step
// against the equations through the batch interface, and three closed forms through the engine:
//   (a) a sphere rolling on a plane with fully mobilised resistance decelerates at (5/7) mu_r g;
//   (b) a sphere on a plane under an external torque below mu_r R* F_n comes to rest with the
//       spring torque equal to the applied torque (and the rolling angle tau / k_r), and rolls
//       with angular acceleration (tau - mu_r R* F_n) / (I + m l^2) above it;
//   (c) the undamped rolling oscillation has the period 2 pi sqrt(I_eff / k_r), with
//       I_eff = I + m R^2 = 7/5 m R^2 for a sphere rolling about its contact point on a plane;
//       with damping, the decay and period of a damping ratio eta_r.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "../../plugins/jkr/jkr.hpp"
#include "support/contact_probe.hpp"
#include "support/engine_fixtures.hpp"
#include "tilth/error.hpp"

using tilth::Vec3;
using tilth::testing::ModelUnderTest;
using tilth::testing::SoilWorld;
using std::numbers::pi;

namespace {

constexpr double radius = 1.5e-3;  // m
constexpr double g = 9.81;         // m/s^2
const tilth::abi::MaterialProperties soil{2610.0, 1.15e7, 0.41};
const double youngs = tilth::plugin::effective_youngs_modulus(soil, soil);  // E* of soil on soil (the wall is soil too)
const double shear = tilth::plugin::effective_shear_modulus(soil, soil);    // G*

// The epsd parameters (a Parameters object takes each name once, so every variant is built whole).
tilth::Parameters epsd(double stiffness_factor = 2.25, double damping_ratio = 0.3, const char* model = "epsd") {
  tilth::Parameters p;
  p.set("rolling_model", std::string(model)).set("rolling_stiffness_factor", stiffness_factor).set("rolling_damping_ratio", damping_ratio);
  return p;
}

// A model with its extra parameters, and the surface energy it has (for the closed forms).
struct Case {
  ModelUnderTest model;
  double surface_energy;  // J/m^2
};

std::vector<Case> epsd_cases(double stiffness_factor, double damping_ratio, bool with_cohesion, const char* model = "epsd") {
  std::vector<Case> cases;
  cases.push_back({{"hertz_mindlin", epsd(stiffness_factor, damping_ratio, model)}, 0.0});
  for (double gamma : {0.0, 0.4}) {
    if (gamma > 0.0 && !with_cohesion) continue;
    tilth::Parameters p = epsd(stiffness_factor, damping_ratio, model);
    p.set("surface_energy", gamma);
    cases.push_back({{"jkr", p}, gamma});
  }
  return cases;
}

// The normal contact stiffness S_n (N/m) the model uses at overlap delta against the plane (R* = R):
// 2 E* sqrt(R delta) for Hertz, 2 E* a with the JKR contact radius otherwise.
double normal_stiffness(double overlap, double surface_energy) {
  const double a = surface_energy > 0.0 ? tilth::plugins::jkr_contact_radius(overlap, radius, youngs, surface_energy, 0.0)
                                        : std::sqrt(radius * overlap);
  return 2.0 * youngs * a;
}

// Places one sphere on a plane z = 0 and lets it settle under gravity (s).
void settle(SoilWorld& world, double seconds) {
  auto& sim = *world.simulation;
  sim.settings().gravity = Vec3(0, 0, -g);
  world.add_plane(Vec3::Zero(), Vec3::UnitZ());
  sim.add_particle(Vec3(0, 0, radius), radius, world.soil);
  sim.step();
  const auto steps = static_cast<int>(seconds / sim.time_step());
  for (int k = 0; k < steps; ++k) sim.step();
}

}  // namespace

TEST_SUITE("rolling_epsd") {
  TEST_CASE("one step of the rolling spring-dashpot against Ai et al.'s equations") {
    auto host = tilth::testing::build_tree_plugins();
    const double mu_r = 0.1, factor = 2.25, eta = 0.3, dt = 1e-6;
    const double mass = soil.density * 4.0 / 3.0 * pi * radius * radius * radius;
    for (const std::string name : {"hertz_mindlin", "jkr"}) {
      CAPTURE(name);
      tilth::Parameters p = epsd(factor, eta);
      p.set("restitution", 0.5).set("friction", 0.5).set("rolling_friction", mu_r);
      if (name == "jkr") p.set("surface_energy", 0.0);
      tilth::testing::ContactProbe probe(*host, name, soil, soil, p);
      CHECK(probe.history().size() == (name == "jkr" ? 7U : 6U));
      const std::size_t spring = name == "jkr" ? 4 : 3;
      const double overlap = 2e-6, r_star = 0.5 * radius;
      const Vec3 n = Vec3(0.2, -0.1, 1.0).normalized();
      const Vec3 omega_i(3.0, -2.0, 5.0), omega_j(-1.0, 0.5, 2.0);
      const auto out = probe.evaluate(overlap, n, Vec3::Zero(), omega_i, omega_j, radius, radius, mass, mass, dt);
      // Expected: w_r, the tangential part of omega_i - omega_j; k_r = 2.25 mu_r^2 S_n R*^2;
      // I_r of two equal spheres = (7/5 m R^2) / 2; C_r = eta 2 sqrt(I_r k_r).
      const Vec3 relative = omega_i - omega_j;
      const Vec3 w_r = relative - relative.dot(n) * n;
      const double s_n = 2.0 * youngs * std::sqrt(r_star * overlap);
      const double k_r = factor * mu_r * mu_r * s_n * r_star * r_star;
      const double c_r = eta * 2.0 * std::sqrt(0.7 * mass * radius * radius * k_r);
      const Vec3 expected_spring = -k_r * dt * w_r;
      const Vec3 expected_torque = expected_spring - c_r * w_r;
      REQUIRE(expected_torque.norm() < mu_r * r_star * 4.0 / 3.0 * youngs * std::sqrt(r_star) * std::pow(overlap, 1.5));  // below the limit
      for (int k = 0; k < 3; ++k) CHECK(probe.history()[spring + k] == doctest::Approx(expected_spring[k]).epsilon(1e-12));
      CHECK((out.torque_i - expected_torque).norm() <= 1e-12 * expected_torque.norm());
      CHECK((out.torque_j + out.torque_i).norm() == 0.0);  // an internal couple: -torque_i on j
      CHECK(std::abs(out.torque_i.dot(n)) <= 1e-12 * out.torque_i.norm());  // twisting is not resisted

      // A turned normal: the stored spring is rotated into the new tangent plane, keeping its
      // length, before the increment (here zero: no relative rotation).
      const Vec3 n2 = (n + Vec3(0.0, 0.05, 0.0)).normalized();
      const double length = expected_spring.norm();
      probe.evaluate(overlap, n2, Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), radius, radius, mass, mass, dt);
      const Vec3 rotated(probe.history()[spring], probe.history()[spring + 1], probe.history()[spring + 2]);
      CHECK(std::abs(rotated.dot(n2)) <= 1e-15 * length);
      CHECK(rotated.norm() == doctest::Approx(length).epsilon(1e-12));

      // A large relative rotation: fully mobilised, |torque| = mu_r R* F_n exactly and no dashpot.
      const auto full = probe.evaluate(overlap, n2, Vec3::Zero(), Vec3(0.0, 4e5, 0.0), Vec3::Zero(), radius, radius, mass, mass, dt);
      const double limit = mu_r * r_star * 4.0 / 3.0 * youngs * std::sqrt(r_star) * std::pow(overlap, 1.5);
      CHECK(full.torque_i.norm() == doctest::Approx(limit).epsilon(1e-12));
      const Vec3 spring_now(probe.history()[spring], probe.history()[spring + 1], probe.history()[spring + 2]);
      CHECK((full.torque_i - spring_now).norm() == 0.0);

      // Against a wall (radius_j = 0): I_r = 7/5 m R^2 of the sphere; the wall's own rotation counts.
      probe.history().assign(probe.history().size(), 0.0);
      const Vec3 wall_omega(0.0, 1.0, 0.0);
      const auto wall = probe.evaluate(overlap, Vec3::UnitZ(), Vec3::Zero(), Vec3(2.0, 0.0, 0.0), wall_omega, radius, 0.0, mass, 0.0, dt);
      const double s_n_wall = 2.0 * youngs * std::sqrt(radius * overlap);
      const double k_r_wall = factor * mu_r * mu_r * s_n_wall * radius * radius;
      const double c_r_wall = eta * 2.0 * std::sqrt(1.4 * mass * radius * radius * k_r_wall);
      const Vec3 w_wall(2.0, -1.0, 0.0);
      const Vec3 expected_wall = -k_r_wall * dt * w_wall - c_r_wall * w_wall;
      CHECK((wall.torque_i - expected_wall).norm() <= 1e-12 * expected_wall.norm());
      CHECK((wall.torque_j + wall.torque_i).norm() == 0.0);

      // Contact lost: the spring is forgotten.
      probe.evaluate(-1e-7, Vec3::UnitZ(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), radius, radius, mass, mass, dt);
      for (double h : probe.history()) CHECK(h == 0.0);
    }
  }

  TEST_CASE("the rolling inertia follows the masses when the two materials differ") {
    // The model knows the pair's two densities but not which body has which; I_r must come out
    // right for either assignment.
    auto host = tilth::testing::build_tree_plugins();
    const tilth::abi::MaterialProperties light{1000.0, 1e7, 0.3}, heavy{8000.0, 1e7, 0.3};
    const double r_i = 1e-3, r_j = 2e-3, mu_r = 0.1, eta = 0.5, dt = 1e-7, overlap = 1e-6;
    tilth::Parameters p = epsd(2.25, eta);
    p.set("restitution", 0.5).set("friction", 0.5).set("rolling_friction", mu_r);
    tilth::testing::ContactProbe probe(*host, "hertz_mindlin", light, heavy, p);
    for (bool i_is_light : {true, false}) {
      CAPTURE(i_is_light);
      const double rho_i = i_is_light ? light.density : heavy.density, rho_j = i_is_light ? heavy.density : light.density;
      const double m_i = rho_i * 4.0 / 3.0 * pi * r_i * r_i * r_i, m_j = rho_j * 4.0 / 3.0 * pi * r_j * r_j * r_j;
      probe.history().assign(probe.history().size(), 0.0);
      const Vec3 w(0.0, 1.0, 0.0);
      const auto out = probe.evaluate(overlap, Vec3::UnitZ(), Vec3::Zero(), w, Vec3::Zero(), r_i, r_j, m_i, m_j, dt);
      const double r_star = r_i * r_j / (r_i + r_j);
      const double k_r = 2.25 * mu_r * mu_r * 2.0 * tilth::plugin::effective_youngs_modulus(light, heavy) * std::sqrt(r_star * overlap) *
                         r_star * r_star;
      const double inertia = 1.0 / (1.0 / (1.4 * m_i * r_i * r_i) + 1.0 / (1.4 * m_j * r_j * r_j));  // Ai et al.'s I_r
      const double expected = -k_r * dt - eta * 2.0 * std::sqrt(inertia * k_r);
      CHECK(out.torque_i.y() == doctest::Approx(expected).epsilon(1e-12));
    }
  }

  TEST_CASE("rolling parameters are checked") {
    auto host = tilth::testing::build_tree_plugins();
    auto create = [&](const std::string& model, tilth::Parameters p) {
      p.set("restitution", 0.5).set("friction", 0.5);
      if (model == "jkr") p.set("surface_energy", 0.0);
      return host->create_contact_model(model, {soil, soil, p.view()});
    };
    for (const std::string model : {"hertz_mindlin", "jkr"}) {
      CAPTURE(model);
      const std::size_t base = model == "jkr" ? 4 : 3;
      CHECK(create(model, {})->history_slots() == base);
      tilth::Parameters constant;
      constant.set("rolling_model", std::string("constant")).set("rolling_damping_ratio", 0.5);
      CHECK(create(model, constant)->history_slots() == base);  // no history paid for without epsd
      CHECK(create(model, epsd())->history_slots() == base + 3);
      tilth::Parameters unknown;
      unknown.set("rolling_model", std::string("epsd2"));
      CHECK_THROWS_WITH_AS(create(model, unknown), doctest::Contains("rolling_model"), tilth::Error);
      CHECK_THROWS_WITH_AS(create(model, epsd(0.0, 0.3)), doctest::Contains("rolling_stiffness_factor"), tilth::Error);
      CHECK_THROWS_WITH_AS(create(model, epsd(2.25, -0.1)), doctest::Contains("rolling_damping_ratio"), tilth::Error);
      tilth::Parameters typo = epsd();
      typo.set("rolling_stifness_factor", 1.0);
      CHECK_THROWS_WITH_AS(create(model, typo), doctest::Contains("rolling_stiffness_factor"), tilth::Error);  // named among the accepted
    }
  }

  TEST_CASE("(a) fully mobilised epsd resistance decelerates a rolling sphere at (5/7) mu_r g") {
    for (const auto& c : epsd_cases(2.25, 0.3, true)) {
      for (double mu_r : {0.05, 0.2}) {
        CAPTURE(c.model.name);
        CAPTURE(c.surface_energy);
        CAPTURE(mu_r);
        SoilWorld world(c.model, 0.5, 0.6, mu_r);
        settle(world, 0.04);
        const double measured = tilth::testing::rolling_deceleration(*world.simulation), expected = 5.0 / 7.0 * mu_r * g;
        REQUIRE(std::isfinite(measured));
        MESSAGE(fmt::format("{} gamma {} mu_r {}: deceleration {:.6f} m/s^2, (5/7) mu_r g = {:.6f}, error {:+.3f} %", c.model.name,
                            c.surface_energy, mu_r, measured, expected, 100.0 * (measured / expected - 1.0)));
        CHECK(measured == doctest::Approx(expected).epsilon(0.01));
      }
    }
  }

  TEST_CASE("(b) an external torque below mu_r R* F_n is held at rest by the spring; above it the sphere rolls") {
    const double mu_r = 0.2;
    const auto cases = epsd_cases(2.25, 0.3, true), constant_cases = epsd_cases(2.25, 0.3, true, "constant");
    for (std::size_t model_index = 0; model_index < cases.size(); ++model_index) {
      const Case& c = cases[model_index];
      for (double fraction : {0.5, 0.95, 1.1}) {
        CAPTURE(c.model.name);
        CAPTURE(c.surface_energy);
        CAPTURE(fraction);
        SoilWorld world(c.model, 0.5, 0.6, mu_r);
        settle(world, 0.04);
        auto& sim = *world.simulation;
        auto& p = sim.particles();
        const double dt = sim.time_step();
        const double mass = p.mass[0], inertia = p.inertia[0];
        // At rest the elastic normal force carries the weight (with cohesion F_JKR = m g too).
        const double limit = mu_r * radius * mass * g;
        const double torque = fraction * limit;
        const double x0 = p.position[0].x(), overlap = radius - p.position[0].z(), arm = radius - overlap;
        // The external torque about y, given as two half-step impulses around the core's step, so
        // that it enters the velocity Verlet step like the contact torque does.
        auto step_with_torque = [&] {
          p.angular_velocity[0].y() += 0.5 * torque * dt / inertia;
          sim.step();
          p.angular_velocity[0].y() += 0.5 * torque * dt / inertia;
        };
        if (fraction < 1.0) {
          for (int k = 0; k < 12000; ++k) step_with_torque();
          double largest_spin = 0.0;
          for (int k = 0; k < 500; ++k) {
            step_with_torque();
            largest_spin = std::max(largest_spin, p.angular_velocity[0].norm());
          }
          const double k_r = 2.25 * mu_r * mu_r * normal_stiffness(overlap, c.surface_energy) * radius * radius;
          MESSAGE(fmt::format("{} gamma {} torque {} of the limit: contact torque {:.6e} N m vs applied {:.6e} N m (error {:.2e}), "
                              "|omega| <= {:.2e} rad/s, displacement {:.6e} m vs l tau / k_r = {:.6e} m",
                              c.model.name, c.surface_energy, fraction, -p.torque[0].y(), torque, std::abs(p.torque[0].y() + torque) / torque,
                              largest_spin, p.position[0].x() - x0, arm * torque / k_r));
          // Static balance: the (spring) torque of the contact equals the applied one, at rest.
          CHECK(std::abs(p.torque[0].y() + torque) <= 1e-3 * torque);
          CHECK(largest_spin < 1e-4);
          CHECK(p.velocity[0].norm() < 1e-7);
          // Below the limit all the way (no overshoot past it): the rolling angle is tau / k_r.
          if (fraction <= 0.5) CHECK(p.position[0].x() - x0 == doctest::Approx(arm * torque / k_r).epsilon(0.01));

          // The constant directional torque under the same load never settles.
          SoilWorld reference(constant_cases[model_index].model, 0.5, 0.6, mu_r);
          settle(reference, 0.04);
          auto& q = reference.simulation->particles();
          double chatter = 0.0;
          for (int k = 0; k < 12500; ++k) {
            q.angular_velocity[0].y() += 0.5 * torque * dt / inertia;
            reference.simulation->step();
            q.angular_velocity[0].y() += 0.5 * torque * dt / inertia;
            if (k >= 12000) chatter = std::max(chatter, q.angular_velocity[0].norm());
          }
          MESSAGE(fmt::format("  constant torque model: |omega| up to {:.2e} rad/s at the end", chatter));
          CHECK(chatter > 100.0 * largest_spin);
        } else {
          for (int k = 0; k < 2000; ++k) step_with_torque();
          const double w1 = p.angular_velocity[0].y(), t1 = sim.time();
          for (int k = 0; k < 4000; ++k) step_with_torque();
          const double w2 = p.angular_velocity[0].y(), t2 = sim.time();
          // Rolling without slip about the contact point: (I + m l^2) alpha = tau - mu_r R* F_n.
          const double expected = (torque - limit) / (inertia + mass * arm * arm);
          const double measured = (w2 - w1) / (t2 - t1);
          MESSAGE(fmt::format("{} gamma {} torque {} of the limit: angular acceleration {:.5f} rad/s^2, expected {:.5f} ({:+.3f} %)",
                              c.model.name, c.surface_energy, fraction, measured, expected, 100.0 * (measured / expected - 1.0)));
          CHECK(measured == doctest::Approx(expected).epsilon(0.01));
          CHECK(std::abs(p.velocity[0].x() - arm * p.angular_velocity[0].y()) < 1e-3 * p.velocity[0].x());  // rolls, does not slide
        }
      }
    }
  }

  TEST_CASE("(c) the rolling oscillation: period 2 pi sqrt(I_eff / k_r) undamped, decay at eta_r damped") {
    // A sphere on a plane, at its static overlap, restitution 1 (no normal or tangential
    // dashpot). Rolling about the contact point, I_eff = I + m R^2 = 2/5 m R^2 + m R^2 = 7/5 m R^2,
    // and k_r = 2.25 mu_r^2 S_n R^2 with S_n = 2 E* sqrt(R delta) (R* = R on a plane).
    // The tangential spring S_t is finite, so the exact small-oscillation problem has two
    // degrees of freedom, x (centre) and theta (rotation), coupled through the slip x - l theta:
    //   m x'' = -S_t (x - l theta),  I theta'' = S_t l (x - l theta) - k_r theta,
    //   m I w^4 - (S_t I + m S_t l^2 + m k_r) w^2 + S_t k_r = 0,
    // whose slow root tends to k_r / (I + m l^2) as k_r / (S_t l^2) -> 0. The sphere is started in
    // that slow mode (x'/theta' = S_t l / (S_t - m w^2)), so the fast one stays quiet.
    for (double eta : {0.0, 0.3}) {
      for (const auto& c : epsd_cases(2.25, eta, false)) {
        for (double mu_r : {0.02, 0.1}) {
          if (eta > 0.0 && mu_r > 0.05) continue;
          CAPTURE(c.model.name);
          CAPTURE(mu_r);
          CAPTURE(eta);
          SoilWorld world(c.model, 1.0, 0.6, mu_r);
          auto& sim = *world.simulation;
          sim.settings().gravity = Vec3(0, 0, -g);
          world.add_plane(Vec3::Zero(), Vec3::UnitZ());
          const double mass = soil.density * 4.0 / 3.0 * pi * radius * radius * radius, inertia = 0.4 * mass * radius * radius;
          const double overlap = std::pow(mass * g / (4.0 / 3.0 * youngs * std::sqrt(radius)), 2.0 / 3.0);  // Hertz: F_n = m g
          const double arm = radius - overlap;
          const double s_n = 2.0 * youngs * std::sqrt(radius * overlap), s_t = 8.0 * shear * std::sqrt(radius * overlap);
          const double k_r = 2.25 * mu_r * mu_r * s_n * radius * radius;
          const double rigid = 2.0 * pi * std::sqrt(7.0 / 5.0 * mass * radius * radius / k_r);  // the closed form of the brief
          const double b = s_t * inertia + mass * s_t * arm * arm + mass * k_r;
          // The smaller root, written without the cancellation of b - sqrt(b^2 - ...).
          const double slow_sq = 2.0 * s_t * k_r / (b + std::sqrt(b * b - 4.0 * mass * inertia * s_t * k_r));
          const double coupled = 2.0 * pi / std::sqrt(slow_sq);
          // Amplitude: the spring torque peaks at 30 % of mu_r R F_n, so it never mobilises fully.
          const double omega0 = 0.3 * mu_r * radius * mass * g * std::sqrt(slow_sq) / k_r;
          const double shape = s_t * arm / (s_t - mass * slow_sq);
          sim.add_particle(Vec3(0, 0, arm), radius, world.soil, Vec3(shape * omega0, 0, 0));
          auto& p = sim.particles();
          p.angular_velocity[0] = Vec3(0, omega0, 0);
          sim.settings().time_step = 0.19 * tilth::testing::rayleigh_time_of_seed_soil(radius);  // the default, known before the first step
          const double dt = *sim.settings().time_step;
          std::vector<double> crossings, peaks;  // peaks: the largest omega of each positive half cycle
          double previous = omega0, half_cycle_peak = 0.0;
          const int steps = static_cast<int>((eta > 0.0 ? 4.3 : 6.3) * coupled / dt);
          for (int k = 0; k < steps; ++k) {
            sim.step();
            const double w = p.angular_velocity[0].y();
            if ((w < 0.0) != (previous < 0.0)) crossings.push_back(sim.time() - dt * w / (w - previous));
            if (w > 0.0 && !crossings.empty()) half_cycle_peak = std::max(half_cycle_peak, w);
            if (w < 0.0 && previous >= 0.0 && half_cycle_peak > 0.0) peaks.push_back(std::exchange(half_cycle_peak, 0.0));
            previous = w;
          }
          REQUIRE(crossings.size() >= (eta > 0.0 ? 5U : 10U));
          const double period = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
          if (eta == 0.0) {
            MESSAGE(fmt::format("{} mu_r {}: period {:.6e} s; 2 pi sqrt(7/5 m R^2 / k_r) = {:.6e} s ({:+.3f} %); "
                                "with the finite tangential spring {:.6e} s ({:+.3f} %)",
                                c.model.name, mu_r, period, rigid, 100.0 * (period / rigid - 1.0), coupled, 100.0 * (period / coupled - 1.0)));
            CHECK(period == doctest::Approx(coupled).epsilon(0.002));
            if (mu_r <= 0.02) CHECK(period == doctest::Approx(rigid).epsilon(0.01));
            // Undamped: the amplitude stays.
            REQUIRE(peaks.size() >= 4);
            CHECK(peaks.back() == doctest::Approx(peaks.front()).epsilon(0.005));
          } else {
            // Damped at eta_r of critical: successive peaks fall by exp(-2 pi eta / sqrt(1 - eta^2)),
            // and the period is 2 pi / (w_n sqrt(1 - eta^2)).
            REQUIRE(peaks.size() >= 3);
            double decrement = 0.0;
            for (std::size_t k = 1; k < 3; ++k) decrement += std::log(peaks[k - 1] / peaks[k]) / 2.0;
            const double measured_eta = decrement / std::sqrt(4.0 * pi * pi + decrement * decrement);
            const double damped = rigid / std::sqrt(1.0 - eta * eta);
            MESSAGE(fmt::format("{} mu_r {} eta {}: damping ratio from the decay {:.5f} ({:+.3f} %), damped period {:.6e} s vs {:.6e} s "
                                "({:+.3f} %)",
                                c.model.name, mu_r, eta, measured_eta, 100.0 * (measured_eta / eta - 1.0), period, damped,
                                100.0 * (period / damped - 1.0)));
            CHECK(measured_eta == doctest::Approx(eta).epsilon(0.01));
            CHECK(period == doctest::Approx(damped).epsilon(0.01));
          }
        }
      }
    }
  }
}
