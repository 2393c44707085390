// SPDX-License-Identifier: MIT
// The embedding API refuses what it cannot run, by name, instead of crashing, hanging or
// stepping on with NaN; and a radius changed between steps is searched with.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "support/engine_fixtures.hpp"
#include "tilth/error.hpp"
#include "tilth/shapes.hpp"

using tilth::Vec3;
using tilth::testing::ModelUnderTest;
using tilth::testing::SoilWorld;

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
constexpr double infinity = std::numeric_limits<double>::infinity();

// Two spheres of 1 cm far apart, gravity off.
SoilWorld two_spheres() {
  SoilWorld world(ModelUnderTest{"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
  world.simulation->add_particle(Vec3(0, 0, 0), 0.01, world.soil);
  world.simulation->add_particle(Vec3(0.5, 0, 0), 0.01, world.soil);
  return world;
}

}  // namespace

TEST_SUITE("core") {
  TEST_CASE("time_step_needed refuses a material out of range and a radius not positive") {
    SoilWorld world = two_spheres();
    world.simulation->initialise();
    CHECK(world.simulation->time_step_needed(world.soil, 0.01) > 0.0);
    CHECK_THROWS_WITH_AS((void)world.simulation->time_step_needed(7, 0.01), doctest::Contains("material id 7 out of range"), tilth::Error);
    CHECK_THROWS_WITH_AS((void)world.simulation->time_step_needed(world.soil, -0.01), doctest::Contains("radius must be positive"),
                         tilth::Error);
    CHECK_THROWS_AS((void)world.simulation->time_step_needed(world.soil, not_a_number), tilth::Error);
  }

  TEST_CASE("a stop condition that can never be met is refused, not run forever") {
    const auto refused = [](auto&& set, const char* part) {
      SoilWorld world = two_spheres();
      tilth::StopConditions stop;
      set(stop);
      CHECK_THROWS_WITH_AS((void)world.simulation->run(stop), doctest::Contains(part), tilth::Error);
    };
    refused([](tilth::StopConditions& s) { s.end_time = not_a_number; }, "end_time must be finite");
    refused([](tilth::StopConditions& s) { s.end_time = infinity; }, "end_time must be finite");
    refused([](tilth::StopConditions& s) { s.kinetic_energy_per_particle = -1.0; }, "kinetic_energy_per_particle must be positive");
    refused([](tilth::StopConditions& s) { s.max_speed = 0.0; }, "max_speed must be positive");
    refused([](tilth::StopConditions& s) { s.max_steps = 10, s.settle_after = not_a_number; }, "settle_after must be >= 0");
    SoilWorld world = two_spheres();
    tilth::StopConditions stop;
    stop.max_speed = 1.0;  // both at rest: met at the first check
    CHECK(world.simulation->run(stop).stop_reason == "max_speed");
  }

  TEST_CASE("a radius grown through particles() between steps is searched with at the next step") {
    // Spheres 0.5 m apart: a radius of 0.495 m makes them overlap by 5 mm. Built that way from
    // the start, the pair pushes apart; grown after a step, it must do the same.
    auto speed_after_growth = [](bool grown_later) {
      SoilWorld world(ModelUnderTest{"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
      world.simulation->add_particle(Vec3(0, 0, 0), grown_later ? 0.01 : 0.495, world.soil);
      world.simulation->add_particle(Vec3(0.5, 0, 0), 0.01, world.soil);
      world.simulation->step();
      auto& p = world.simulation->particles();
      const double mass = 2610.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.495, 3);  // the seed soil's density
      p.radius[0] = 0.495, p.mass[0] = mass, p.inertia[0] = 0.4 * mass * 0.495 * 0.495;
      world.simulation->step(200);
      return world.simulation->particles().velocity[1].x();
    };
    const double built = speed_after_growth(false), grown = speed_after_growth(true);
    CHECK(built > 0.0);
    CHECK(grown > 0.0);
    CHECK(grown == doctest::Approx(built).epsilon(0.05));
  }

  TEST_CASE("the particle store's arrays must keep one length; remove_if and permute check their input") {
    SoilWorld world = two_spheres();
    world.simulation->step();
    auto& p = world.simulation->particles();
    CHECK_THROWS_WITH_AS(p.remove_if(std::vector<bool>(1, true)), doctest::Contains("the mask has 1 entries for 2 particles"), tilth::Error);
    CHECK_THROWS_WITH_AS(p.permute({0, 0}), doctest::Contains("not a permutation"), tilth::Error);
    CHECK_THROWS_WITH_AS(p.permute({0, 7}), doctest::Contains("not a permutation"), tilth::Error);
    CHECK(p.size() == 2);
    p.position.pop_back();
    CHECK_THROWS_WITH_AS(world.simulation->step(), doctest::Contains("position array holds 1 values for 2 particles"), tilth::Error);
  }

  TEST_CASE("non-finite or inverted settings, particles and bodies are refused by name") {
    {
      SoilWorld world = two_spheres();
      CHECK_THROWS_WITH_AS(world.simulation->add_particle(Vec3(not_a_number, 0, 0), 0.01, world.soil), doctest::Contains("must be finite"),
                           tilth::Error);
      tilth::GeometryBody body;
      body.name = "floor";
      body.shape = tilth::make_plane();
      body.material = world.wall;
      body.position = Vec3(not_a_number, 0, 0);
      CHECK_THROWS_WITH_AS(world.simulation->add_geometry(body), doctest::Contains("geometry 'floor' at t = 0 s has a non-finite position"),
                           tilth::Error);
      body.position = Vec3(0, 0, -1);
      const tilth::GeometryId floor = world.simulation->add_geometry(body);
      world.simulation->step();
      world.simulation->geometry()[floor].velocity = Vec3(not_a_number, 0, 0);
      CHECK_THROWS_WITH_AS(world.simulation->step(), doctest::Contains("non-finite velocity"), tilth::Error);
    }
    const auto refused_at_set_up = [](auto&& change, const char* part) {
      SoilWorld world = two_spheres();
      change(*world.simulation);
      CHECK_THROWS_WITH_AS(world.simulation->initialise(), doctest::Contains(part), tilth::Error);
    };
    refused_at_set_up([](tilth::Simulation& s) { s.settings().skin = -1e-3; }, "skin must be >= 0");
    refused_at_set_up([](tilth::Simulation& s) { s.settings().skin = not_a_number; }, "skin must be >= 0");
    refused_at_set_up([](tilth::Simulation& s) { s.settings().threads = 0; }, "threads must be at least 1");
    refused_at_set_up([](tilth::Simulation& s) { s.settings().gravity = Vec3(0, 0, not_a_number); }, "gravity must be finite");
    refused_at_set_up([](tilth::Simulation& s) { s.settings().domain = std::pair{Vec3(1, 1, 1), Vec3(-1, -1, -1)}; },
                      "must exceed the lower");
    SoilWorld world = two_spheres();
    world.simulation->step();
    world.simulation->particles().mass[0] = -1.0;
    CHECK_THROWS_WITH_AS(world.simulation->step(), doctest::Contains("has mass -1 kg"), tilth::Error);
  }
}
