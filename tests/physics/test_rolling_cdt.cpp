// SPDX-License-Identifier: MIT
// The LIGGGHTS-convention constant directional rolling torque (rolling_model = "cdt", LIGGGHTS
// 3.8 rolling_model_cdt.h) in hertz_mindlin and jkr:
//   tau_i = -mu_r |F_n| R* (w - (w.n) n) / |w|,  w = omega_i - omega_j,  tau_j = -tau_i,
// with R* the effective radius (a wall: the sphere's radius). One call through the batch
// interface against that formula, and two closed forms through the engine: a sphere rolling on
// a plane decelerates at (5/7) mu_r g (as with the default EDEM torque, since R* = R against a
// wall), and a sphere spinning about the contact normal keeps its spin (the twisting part is
// not resisted), where the default torque stops it.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>

#include "support/contact_probe.hpp"
#include "tilth/plugin/hertzian.hpp"
#include "support/engine_fixtures.hpp"
#include "tilth/error.hpp"

using tilth::Vec3;
using tilth::testing::SoilWorld;
using std::numbers::pi;

namespace {

constexpr double radius = 1.5e-3;  // m
constexpr double g = 9.81;         // m/s^2
const tilth::abi::MaterialProperties soil{2610.0, 1.15e7, 0.41};

tilth::Parameters cdt_parameters(const std::string& model, double mu_r, double surface_energy) {
  tilth::Parameters p;
  p.set("restitution", 0.5).set("friction", 0.5).set("rolling_friction", mu_r).set("rolling_model", std::string("cdt"));
  if (model == "jkr") p.set("surface_energy", surface_energy);
  return p;
}

// The torque the formula above gives for normal force magnitude `normal_force` (N).
Vec3 expected_torque(double mu_r, double normal_force, double r_star, const Vec3& n, const Vec3& omega_i, const Vec3& omega_j) {
  const Vec3 w = omega_i - omega_j;
  return -mu_r * normal_force * r_star / w.norm() * (w - w.dot(n) * n);
}

// One sphere settled on the plane z = 0 under gravity.
void settle_on_plane(SoilWorld& world) {
  auto& sim = *world.simulation;
  sim.settings().gravity = Vec3(0, 0, -g);
  world.add_plane(Vec3::Zero(), Vec3::UnitZ());
  sim.add_particle(Vec3(0, 0, radius), radius, world.soil);
  const auto steps = static_cast<int>(0.04 / sim.time_step());
  for (int k = 0; k <= steps; ++k) sim.step();
}

}  // namespace

TEST_SUITE("rolling_cdt") {
  TEST_CASE("one call against the LIGGGHTS cdt formula, between spheres and against a wall") {
    auto host = tilth::testing::build_tree_plugins();
    const double mu_r = 0.08, dt = 1e-6, overlap = 2e-6;
    const double mass = soil.density * 4.0 / 3.0 * pi * radius * radius * radius;
    const Vec3 n = Vec3(0.2, -0.1, 1.0).normalized();
    const Vec3 omega_i(3.0, -2.0, 5.0), omega_j(-1.0, 0.5, 2.0);  // with a twisting part about n
    for (const std::string model : {"hertz_mindlin", "jkr"}) {
      for (double gamma : {0.0, 0.4}) {
        if (model == "hertz_mindlin" && gamma > 0.0) continue;
        CAPTURE(model);
        CAPTURE(gamma);
        tilth::testing::ContactProbe probe(*host, model, soil, soil, cdt_parameters(model, mu_r, gamma));
        const auto out = probe.evaluate(overlap, n, Vec3::Zero(), omega_i, omega_j, radius, radius, mass, mass, dt);
        // At rest relative to each other the force is the normal law alone.
        const double normal_force = std::abs(out.force.dot(n));
        REQUIRE(normal_force > 0.0);
        if (gamma == 0.0) {  // Hertz: 4/3 E* sqrt(R*) delta^3/2
          const double youngs = tilth::plugin::effective_youngs_modulus(soil, soil);
          CHECK(normal_force == doctest::Approx(4.0 / 3.0 * youngs * std::sqrt(0.5 * radius) * std::pow(overlap, 1.5)).epsilon(1e-12));
        }
        const Vec3 expected = expected_torque(mu_r, normal_force, 0.5 * radius, n, omega_i, omega_j);
        CHECK((out.torque_i - expected).norm() <= 1e-12 * expected.norm());
        CHECK((out.torque_i + out.torque_j).norm() == 0.0);                  // an internal couple
        CHECK(std::abs(out.torque_i.dot(n)) <= 1e-12 * out.torque_i.norm());  // no twisting torque
        // For equal spheres half of the EDEM torque mu_r |F_n| R on each body, when omega_j = 0
        // and omega_i has no twisting part.
        const Vec3 rolling(0.0, 7.0, 0.0);
        const auto half = probe.evaluate(overlap, Vec3::UnitZ(), Vec3::Zero(), rolling, Vec3::Zero(), radius, radius, mass, mass, dt);
        CHECK(half.torque_i.norm() == doctest::Approx(0.5 * mu_r * normal_force * radius).epsilon(1e-12));
        // Turning together: no relative rotation, no torque.
        const auto together = probe.evaluate(overlap, n, Vec3::Zero(), omega_i, omega_i, radius, radius, mass, mass, dt);
        CHECK(together.torque_i.norm() == 0.0);
        CHECK(together.torque_j.norm() == 0.0);
        // Against a wall (radius_j = 0): R* is the sphere's radius, the wall's own rotation counts.
        const Vec3 wall_omega(0.0, 1.0, 0.5);
        const auto wall = probe.evaluate(overlap, n, Vec3::Zero(), omega_i, wall_omega, radius, 0.0, mass, 0.0, dt);
        const double wall_force = std::abs(wall.force.dot(n));
        const Vec3 expected_wall = expected_torque(mu_r, wall_force, radius, n, omega_i, wall_omega);
        CHECK((wall.torque_i - expected_wall).norm() <= 1e-12 * expected_wall.norm());
        CHECK((wall.torque_i + wall.torque_j).norm() == 0.0);
      }
    }
  }

  TEST_CASE("a sphere rolling on a plane decelerates at (5/7) mu_r g") {
    for (const std::string model : {"hertz_mindlin", "jkr"}) {
      for (double mu_r : {0.05, 0.2}) {
        CAPTURE(model);
        CAPTURE(mu_r);
        tilth::Parameters extra;
        extra.set("rolling_model", std::string("cdt"));
        if (model == "jkr") extra.set("surface_energy", 0.0);
        SoilWorld world({model, extra}, 0.5, 0.6, mu_r);
        settle_on_plane(world);
        const double measured = tilth::testing::rolling_deceleration(*world.simulation), expected = 5.0 / 7.0 * mu_r * g;
        REQUIRE(std::isfinite(measured));
        MESSAGE(fmt::format("{} cdt mu_r {}: deceleration {:.6f} m/s^2, (5/7) mu_r g = {:.6f}", model, mu_r, measured, expected));
        CHECK(measured == doctest::Approx(expected).epsilon(0.01));
      }
    }
  }

  TEST_CASE("spin about the contact normal is not resisted by cdt; the EDEM torque stops it") {
    auto spin_left = [](const char* rolling_model) {
      tilth::Parameters extra;
      extra.set("rolling_model", std::string(rolling_model));
      SoilWorld world({"hertz_mindlin", extra}, 0.5, 0.6, 0.1);
      settle_on_plane(world);
      auto& sim = *world.simulation;
      auto& p = sim.particles();
      p.velocity[0].setZero();
      p.angular_velocity[0] = Vec3(0.0, 0.0, 20.0);  // rad/s about the plane's normal
      for (int k = 0; k < 2000; ++k) sim.step();
      return p.angular_velocity[0].z();
    };
    CHECK(spin_left("cdt") == doctest::Approx(20.0).epsilon(1e-9));
    // The default torque acts on the whole angular velocity: -mu_r F_n R, so the spin falls by
    // mu_r m g R t / I; after 2000 steps it has stopped (and chatters about zero).
    CHECK(std::abs(spin_left("constant")) < 1.0);
  }

  TEST_CASE("rolling_model names cdt among the accepted") {
    auto host = tilth::testing::build_tree_plugins();
    for (const std::string model : {"hertz_mindlin", "jkr"}) {
      tilth::Parameters p = cdt_parameters(model, 0.04, 0.0);
      CHECK_NOTHROW(tilth::testing::ContactProbe(*host, model, soil, soil, p));
      tilth::Parameters wrong;
      wrong.set("restitution", 0.5).set("friction", 0.5).set("rolling_model", std::string("ctd"));
      if (model == "jkr") wrong.set("surface_energy", 0.0);
      CHECK_THROWS_WITH_AS(tilth::testing::ContactProbe(*host, model, soil, soil, wrong), doctest::Contains("constant, epsd, cdt"), tilth::Error);
    }
  }
}
