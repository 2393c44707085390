// SPDX-License-Identifier: MIT
// physics.md cases 2, 3, 4 and 6 through the whole engine, for every Hertzian reference model.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "support/engine_fixtures.hpp"
#include "tilth/insertion.hpp"

using tilth::Vec3;
using tilth::testing::ModelUnderTest;
using tilth::testing::SoilWorld;

namespace {

constexpr double radius = 1.5e-3;

std::vector<ModelUnderTest> models_under_test() {
  std::vector<ModelUnderTest> models{{"hertz_mindlin", {}}};
  if (std::filesystem::exists(std::filesystem::path(TILTH_TEST_PLUGIN_DIR) / "tilth_jkr.so")) {
    tilth::Parameters no_cohesion;
    no_cohesion.set("surface_energy", 0.0);
    models.push_back({"jkr", no_cohesion});
  }
  return models;
}

double e_star_soil() {
  const auto soil = tilth::testing::seed_soil();
  const double e = 2.0 * soil.shear_modulus * (1.0 + soil.poisson_ratio);
  return e / (2.0 * (1.0 - soil.poisson_ratio * soil.poisson_ratio));
}

struct Collision {
  double restitution;    // measured rebound / impact normal speed
  double contact_time;   // s
};

// Head-on collision of two spheres (or of one sphere with a plane) at `speed` (m/s).
Collision collide(const ModelUnderTest& model, double restitution, double speed, double dt_fraction, bool with_plane) {
  SoilWorld world(model, restitution, 0.5, 0.0);
  auto& sim = *world.simulation;
  sim.settings().time_step = dt_fraction * tilth::testing::rayleigh_time_of_seed_soil(radius);
  const double gap = 1e-5;
  if (with_plane) {
    world.add_plane(Vec3::Zero(), Vec3::UnitZ());
    sim.add_particle(Vec3(0, 0, radius + gap), radius, world.soil, Vec3(0, 0, -speed));
  } else {
    sim.add_particle(Vec3(0, 0, -radius - gap), radius, world.soil, Vec3(0, 0, 0.5 * speed));
    sim.add_particle(Vec3(0, 0, radius + gap), radius, world.soil, Vec3(0, 0, -0.5 * speed));
  }
  auto& p = sim.particles();
  auto approach = [&] { return with_plane ? -p.velocity[0].z() : p.velocity[0].z() - p.velocity[1].z(); };
  auto overlap = [&] { return with_plane ? radius - p.position[0].z() : 2.0 * radius - (p.position[1] - p.position[0]).norm(); };
  const double impact = approach();
  int steps_in_contact = 0;
  bool touched = false;
  for (int step = 0; step < 1000000; ++step) {
    sim.step();
    if (overlap() > 0.0) {
      touched = true;
      ++steps_in_contact;
    } else if (touched) {
      break;
    }
  }
  return {-approach() / impact, steps_in_contact * sim.time_step()};
}

}  // namespace

TEST_SUITE("engine_cases") {
  TEST_CASE("case 2: restitution of head-on sphere-sphere and sphere-plane collisions") {
    for (const auto& model : models_under_test()) {
      for (bool with_plane : {false, true}) {
        for (double e : {0.2, 0.522, 0.8}) {
          for (double speed : {0.1, 1.0}) {
            CAPTURE(model.name);
            CAPTURE(with_plane);
            CAPTURE(e);
            CAPTURE(speed);
            const Collision fine = collide(model, e, speed, 0.02, with_plane);
            CHECK(fine.restitution == doctest::Approx(e).epsilon(0.015));
            if (e >= 0.5) {
              const Collision coarse = collide(model, e, speed, 0.05, with_plane);
              CHECK(coarse.restitution == doctest::Approx(e).epsilon(0.01));
            }
          }
        }
      }
    }
  }

  TEST_CASE("case 2: Hertz contact time for e -> 1") {
    for (const auto& model : models_under_test()) {
      CAPTURE(model.name);
      const double speed = 0.5;
      const Collision c = collide(model, 1.0, speed, 0.02, false);
      CHECK(c.restitution == doctest::Approx(1.0).epsilon(0.005));
      const double mass = 2610.0 * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
      const double m_star = 0.5 * mass, r_star = 0.5 * radius, e_star = e_star_soil();
      const double expected = 2.87 * std::pow(m_star * m_star / (r_star * e_star * e_star * speed), 0.2);
      CHECK(c.contact_time == doctest::Approx(expected).epsilon(0.01));
    }
  }

  TEST_CASE("case 3: a sphere with rolling blocked slides on an incline when tan(theta) > mu") {
    const double mu = 0.5, g = 9.81, critical = std::atan(mu);
    for (const auto& model : models_under_test()) {
      for (double theta : {critical - 0.02, critical + 0.02, critical + 0.2}) {
        CAPTURE(model.name);
        CAPTURE(theta);
        SoilWorld world(model, 0.5, mu, 0.0);
        auto& sim = *world.simulation;
        world.add_plane(Vec3::Zero(), Vec3::UnitZ());
        sim.add_particle(Vec3(0, 0, radius), radius, world.soil);
        auto& p = sim.particles();
        p.flags[0] = tilth::particle_fixed_rotation;
        // Settle under normal gravity, then tilt gravity to theta about y slowly (a sudden tilt
        // makes the normal contact ring, and the dips in normal force let it slip).
        sim.settings().gravity = Vec3(0, 0, -g);
        for (int k = 0; k < 3000; ++k) sim.step();
        const double x0 = p.position[0].x();
        constexpr int ramp_steps = 3000;
        for (int k = 1; k <= ramp_steps; ++k) {
          const double angle = theta * k / ramp_steps;
          sim.settings().gravity = g * Vec3(std::sin(angle), 0.0, -std::cos(angle));
          sim.step();
        }
        for (int k = 0; k < 2000; ++k) sim.step();
        const double v1 = p.velocity[0].x(), t1 = sim.time();
        for (int k = 0; k < 4000; ++k) sim.step();
        const double v2 = p.velocity[0].x(), t2 = sim.time();
        if (std::tan(theta) < mu) {
          // Only the elastic tangential spring gives: x = m g sin(theta) / S_t at the tilted load.
          const double e_star = e_star_soil(), shear = 1.15e7 / (2.0 * (2.0 - 0.41));
          const double weight = p.mass[0] * g;
          const double overlap = std::pow(weight * std::cos(theta) / (4.0 / 3.0 * e_star * std::sqrt(radius)), 2.0 / 3.0);
          const double stiffness = 8.0 * shear * std::sqrt(radius * overlap);
          CHECK(p.position[0].x() - x0 == doctest::Approx(weight * std::sin(theta) / stiffness).epsilon(0.02));
          CHECK(std::abs(v2) < 1e-4);
        } else {
          const double expected = g * (std::sin(theta) - mu * std::cos(theta));
          CHECK((v2 - v1) / (t2 - t1) == doctest::Approx(expected).epsilon(0.01));
        }
      }
    }
  }

  TEST_CASE("case 4: constant-torque rolling friction decelerates a rolling sphere at (5/7) mu_r g") {
    const double g = 9.81;
    for (const auto& model : models_under_test()) {
      for (double mu_r : {0.05, 0.2}) {
        CAPTURE(model.name);
        CAPTURE(mu_r);
        SoilWorld world(model, 0.5, 0.6, mu_r);
        auto& sim = *world.simulation;
        sim.settings().gravity = Vec3(0, 0, -g);
        world.add_plane(Vec3::Zero(), Vec3::UnitZ());
        sim.add_particle(Vec3(0, 0, radius), radius, world.soil);
        auto& p = sim.particles();
        for (int k = 0; k < 3000; ++k) sim.step();  // settle onto the plane
        const double speed = 0.3;
        p.velocity[0] = Vec3(speed, 0, 0);
        p.angular_velocity[0] = Vec3(0, speed / (radius - (radius - p.position[0].z())), 0);
        for (int k = 0; k < 500; ++k) sim.step();
        const double v1 = p.velocity[0].x(), t1 = sim.time();
        for (int k = 0; k < 2000; ++k) sim.step();
        const double v2 = p.velocity[0].x(), t2 = sim.time();
        REQUIRE(v2 > 0.0);  // still rolling over the measured window
        CHECK(-(v2 - v1) / (t2 - t1) == doctest::Approx(5.0 / 7.0 * mu_r * g).epsilon(0.01));
      }
    }
  }

  TEST_CASE("case 6: an elastic frictionless gas conserves energy to 1e-3 over 1e5 steps") {
    for (const auto& model : models_under_test()) {
      CAPTURE(model.name);
      SoilWorld world(model, 1.0, 0.0, 0.0);
      auto& sim = *world.simulation;
      sim.settings().time_step = 0.05 * tilth::testing::rayleigh_time_of_seed_soil(radius);
      const double side = 0.052;
      for (int d = 0; d < 3; ++d) {
        Vec3 n = Vec3::Zero();
        n[d] = 1.0;
        world.add_plane(Vec3::Zero(), n);
        world.add_plane(side * n, -n);
      }
      tilth::Random random(2024);
      tilth::InsertionSettings settings;
      settings.region.lower = Vec3::Zero();
      settings.region.upper = Vec3::Constant(side);
      settings.sizes = tilth::SizeDistribution::fixed(radius);
      settings.count = 1000;
      auto source = tilth::make_insertion(settings, 11);
      std::vector<tilth::abi::NewParticle> made(1000);
      REQUIRE(source->emit(0.0, {0, nullptr, nullptr}, made.data(), made.size()) == 1000);
      for (const auto& m : made) {
        const Vec3 v(random.uniform() - 0.5, random.uniform() - 0.5, random.uniform() - 0.5);
        sim.add_particle(Vec3(m.position[0], m.position[1], m.position[2]), radius, world.soil, v);
      }
      // Total energy: kinetic plus the elastic energy 8/15 E* sqrt(R*) delta^(5/2) of every contact.
      const double e_star = e_star_soil();
      auto energy = [&] {
        const auto& p = sim.particles();
        double elastic = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
          for (std::size_t j = i + 1; j < p.size(); ++j) {
            const double overlap = 2.0 * radius - (p.position[i] - p.position[j]).norm();
            if (overlap > 0.0) elastic += 8.0 / 15.0 * e_star * std::sqrt(0.5 * radius) * std::pow(overlap, 2.5);
          }
          for (int d = 0; d < 3; ++d)
            for (double wall : {0.0, side}) {
              const double overlap = radius - std::abs(p.position[i][d] - wall);
              // A wall of the same material: E* is that of the soil pair, R* = R.
              if (overlap > 0.0) elastic += 8.0 / 15.0 * e_star * std::sqrt(radius) * std::pow(overlap, 2.5);
            }
        }
        return p.kinetic_energy() + elastic;
      };
      const double before = energy();
      for (int k = 0; k < 100000; ++k) sim.step();
      const double after = energy();
      CHECK(sim.particles().size() == 1000);
      CHECK(std::abs(after - before) / before < 1e-3);
      MESSAGE(fmt::format("{}: relative energy drift over 1e5 steps: {:.3e}", model.name, (after - before) / before));
    }
  }
}
