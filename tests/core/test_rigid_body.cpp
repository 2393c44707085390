// SPDX-License-Identifier: MIT
// Geometry bodies that move under gravity and contact forces.
#include <doctest/doctest.h>

#include <cmath>

#include "support/engine_fixtures.hpp"
#include "tilth/error.hpp"

using tilth::Vec3;

namespace {
tilth::GeometryBody rod(tilth::MaterialId material, double mass) {
  tilth::GeometryBody body;
  body.name = "rod";
  body.shape = tilth::make_cylinder(1.5e-3, 0.1, true, true);
  body.material = material;
  body.dynamics = tilth::RigidBodyDynamics{};
  body.dynamics->mass = mass;
  return body;
}
}  // namespace

TEST_SUITE("rigid_body") {
  TEST_CASE("a rod falls freely, exactly as velocity Verlet integrates g") {
    tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    auto& sim = *world.simulation;
    sim.settings().gravity = Vec3(0, 0, -9.81);
    sim.settings().time_step = 1e-5;
    sim.add_particle(Vec3(1.0, 1.0, 1.0), 1.5e-3, world.soil);  // far away, so there is a world
    sim.particles().flags[0] = tilth::particle_fixed_translation | tilth::particle_fixed_rotation;
    sim.particles().velocity[0].setZero();
    const auto id = sim.add_geometry(rod(world.wall, 5.56e-3));
    sim.geometry()[id].position = Vec3(0, 0, 0.5);
    for (int k = 0; k < 10000; ++k) sim.step();
    const double t = sim.time();
    CHECK(sim.geometry()[id].velocity.z() == doctest::Approx(-9.81 * t).epsilon(1e-12));
    CHECK(sim.geometry()[id].position.z() == doctest::Approx(0.5 - 0.5 * 9.81 * t * t).epsilon(1e-9));
    CHECK(sim.geometry()[id].position.x() == 0.0);
  }

  TEST_CASE("a rod hitting a free sphere conserves momentum along its free axis") {
    tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.7, 0.5, 0.0);
    auto& sim = *world.simulation;  // no gravity
    sim.settings().time_step = 2e-6;
    const double radius = 1.5e-3;
    sim.add_particle(Vec3(0, 0, -radius - 1e-5), radius, world.soil);
    auto body = rod(world.wall, 5.56e-3);
    body.velocity = Vec3(0, 0, -1.0);
    const auto id = sim.add_geometry(std::move(body));
    auto momentum = [&] { return sim.particles().mass[0] * sim.particles().velocity[0].z() + 5.56e-3 * sim.geometry()[id].velocity.z(); };
    const double before = momentum();
    for (int k = 0; k < 2000; ++k) sim.step();
    CHECK(sim.particles().velocity[0].z() < -1.0);  // it was hit and pushed ahead
    CHECK(momentum() == doctest::Approx(before).epsilon(1e-9));
  }

  TEST_CASE("a moving body needs a mass") {
    tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    CHECK_THROWS_WITH_AS(world.simulation->add_geometry(rod(world.wall, 0.0)), doctest::Contains("positive mass"), tilth::Error);
  }
}

TEST_SUITE("rigid_body") {
  TEST_CASE("a body added during a run takes part in contacts from the next step") {
    tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    auto& sim = *world.simulation;
    sim.settings().gravity = Vec3(0, 0, -9.81);
    sim.settings().time_step = 1e-5;
    sim.add_particle(Vec3(0, 0, 0.01), 1.5e-3, world.soil);
    for (int k = 0; k < 10; ++k) sim.step();
    const auto floor = world.add_plane(Vec3::Zero(), Vec3::UnitZ());  // after the first steps
    for (int k = 0; k < 20000; ++k) sim.step();
    CHECK(sim.particles().position[0].z() > 0.0);  // caught by the floor, not fallen through
    CHECK(-sim.geometry()[floor].force.z() == doctest::Approx(sim.particles().mass[0] * 9.81).epsilon(0.05));
  }
}

TEST_SUITE("rigid_body") {
  // A rod dropped through a bed of spheres on a floor: every wall contact (floor and rod) is
  // computed by the team, a part each, and the bodies' forces summed in one order after, so the
  // rod's path is the same bit for bit on 1, 2 and 3 threads, and step(count) is count steps.
  TEST_CASE("a rod dropped through a bed moves the same for any thread count and with step(count)") {
    auto drop = [](int threads, bool batched) {
      tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
      auto& sim = *world.simulation;
      sim.settings().gravity = Vec3(0, 0, -9.81);
      sim.settings().time_step = 1e-5;
      sim.settings().threads = threads;
      sim.settings().sort_particles = true;
      const double radius = 1.5e-3;
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
          for (int k = 0; k < 3; ++k)
            sim.add_particle(Vec3((i - 3.5) * 3.1e-3 + 1e-5 * k, (j - 3.5) * 3.1e-3, radius + k * 3.1e-3), radius, world.soil);
      world.add_plane(Vec3::Zero(), Vec3::UnitZ());
      auto body = rod(world.wall, 5.56e-3);
      body.position = Vec3(0.5e-3, 0, 0.02);  // its tip, 11 mm above the bed
      body.velocity = Vec3(0, 0, -1.0);
      const auto id = sim.add_geometry(std::move(body));
      constexpr int steps = 3000;
      if (batched) sim.step(steps);
      else
        for (int k = 0; k < steps; ++k) sim.step();
      const auto& rod_body = sim.geometry()[id];
      return std::tuple(rod_body.position, rod_body.velocity, rod_body.force, sim.particles().position, sim.wall_contact_count());
    };
    const auto one = drop(1, false);
    const auto& [position, velocity, force, particles, wall_contacts] = one;
    // In free fall it would be at 1.29 m/s; the loose bed (its top at 9.2 mm) slows it to about
    // 0.96 m/s as the rod pushes through (bodies do not touch each other: not the floor).
    MESSAGE("rod tip at ", position.z(), " m, ", velocity.z(), " m/s, ", force.z(), " N; wall contacts ", wall_contacts);
    CHECK(position.z() < 0.009);
    CHECK(velocity.z() > -1.2);
    CHECK(velocity.z() < 0.0);
    CHECK(wall_contacts > 20);  // the floor holds the first layer
    CHECK(drop(2, false) == one);
    CHECK(drop(3, false) == one);
    CHECK(drop(1, true) == one);
    CHECK(drop(2, true) == one);
  }
}
