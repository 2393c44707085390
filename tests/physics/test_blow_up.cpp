// SPDX-License-Identifier: MIT
// A run that blows up (a time step far too large) stops with an error naming the particle,
// the step and the time, instead of running on with infinite or NaN positions.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

#include "support/engine_fixtures.hpp"
#include "tilth/error.hpp"

namespace {
// Spheres of 1 mm in a loose pile on a plane, under gravity.
tilth::testing::SoilWorld pile(double time_step) {
  tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
  world.add_plane(tilth::Vec3::Zero(), tilth::Vec3::UnitZ());
  auto& sim = *world.simulation;
  sim.settings().gravity = tilth::Vec3(0, 0, -9.81);
  sim.settings().time_step = time_step;
  const double radius = 1e-3;
  for (int k = 0; k < 20; ++k)
    sim.add_particle(tilth::Vec3(1.5e-3 * (k % 3), 1.5e-3 * ((k / 3) % 3), radius + 1.9e-3 * (k / 9)), radius, world.soil);
  return world;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
}  // namespace

TEST_SUITE("engine") {
  TEST_CASE("a blown-up run stops with an error naming particle, step and time") {
    // So large a step that the first drift overflows to infinity.
    auto world = pile(1e200);
    tilth::StopConditions stop;
    stop.end_time = 1e203;
    try {
      (void)world.simulation->run(stop);
      FAIL("the run went on to its end with positions " << world.simulation->particles().position[0].transpose());
    } catch (const tilth::Error& error) {
      const std::string message = error.what();
      CAPTURE(message);
      CHECK(contains(message, "particle 0 has a non-finite position"));
      CHECK(contains(message, "at step 1 (t = 1e+200 s)"));
      CHECK(contains(message, "smaller time step"));
    }
  }

  TEST_CASE("a particle added during a run needs an interaction with every material it can meet") {
    tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    auto& sim = *world.simulation;
    tilth::Material tracer_material = tilth::testing::seed_soil();
    tracer_material.name = "tracer";
    const tilth::MaterialId tracer = sim.add_material(tracer_material);
    world.add_plane(tilth::Vec3::Zero(), tilth::Vec3::UnitZ());
    sim.add_particle(tilth::Vec3(0, 0, 1e-3), 1e-3, world.soil);
    sim.step();
    // Before, the first contact of a tracer read an empty model entry.
    CHECK_THROWS_WITH_AS(sim.add_particle(tilth::Vec3(0, 0, 3e-3), 1e-3, tracer),
                         doctest::Contains("add_particle: no interaction is defined between materials 'tracer' and 'soil'"), tilth::Error);
    CHECK(sim.particles().size() == 1);
    sim.add_particle(tilth::Vec3(0, 0, 3e-3), 1e-3, world.soil);  // a material with its models joins as before
    sim.step();
  }

  TEST_CASE("a particle the time step was not sized for is refused after the first step") {
    tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    auto& sim = *world.simulation;
    world.add_plane(tilth::Vec3::Zero(), tilth::Vec3::UnitZ());
    sim.add_particle(tilth::Vec3(0, 0, 1e-3), 1e-3, world.soil);
    sim.step();
    // The step was sized for 1 mm spheres of soil: a smaller one, or one of the wall's material
    // (models set, but no particle of it at set-up), could need a shorter step.
    CHECK_THROWS_WITH_AS(sim.add_particle(tilth::Vec3(0, 0, 3e-3), 0.5e-3, world.soil),
                         doctest::Contains("add_particle: the time step"), tilth::Error);
    CHECK_THROWS_WITH_AS(sim.add_particle(tilth::Vec3(0, 0, 3e-3), 1e-3, world.wall),
                         doctest::Contains("radius 0.001 m and more of other materials"), tilth::Error);
    CHECK(sim.particles().size() == 1);
    sim.add_particle(tilth::Vec3(0, 0, 4e-3), 2e-3, world.soil);  // larger: the contact search widens its reach
    sim.step();
    // A radius shrunk through particles() is caught at the next rebuild (an added particle asks for one).
    sim.particles().radius[0] = 0.4e-3;
    sim.add_particle(tilth::Vec3(0, 0, 9e-3), 1e-3, world.soil);
    CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains("were changed through particles()"), tilth::Error);
  }

  TEST_CASE("a body given a material without models through geometry() is refused at the next rebuild") {
    tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    auto& sim = *world.simulation;
    tilth::Material tracer_material = tilth::testing::seed_soil();
    tracer_material.name = "tracer";
    const tilth::MaterialId tracer = sim.add_material(tracer_material);  // no model with soil
    world.add_plane(tilth::Vec3::Zero(), tilth::Vec3::UnitZ());
    sim.add_particle(tilth::Vec3(0, 0, 1e-3), 1e-3, world.soil);
    sim.step();
    sim.geometry()[0].material = tracer;
    // An added particle is refused at once; a particle moved past the skin asks for a rebuild.
    CHECK_THROWS_WITH_AS(sim.add_particle(tilth::Vec3(0, 0, 4e-3), 1e-3, world.soil), doctest::Contains("'soil' and 'tracer'"),
                         tilth::Error);
    sim.particles().position[0].z() += 1e-2;
    CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains("geometry 'plane0' at t = "), tilth::Error);
  }

  TEST_CASE("a NaN velocity is no rest: a max_speed stop throws instead of stopping") {
    auto world = pile(1e-6);
    auto& p = world.simulation->particles();
    p.velocity[3].x() = std::numeric_limits<double>::quiet_NaN();
    CHECK(std::isnan(p.max_speed()));  // not the fastest of the others
    tilth::StopConditions stop;
    stop.max_speed = 1.0;
    stop.end_time = 1e-3;
    stop.check_interval = 1;
    CHECK_THROWS_WITH_AS((void)world.simulation->run(stop), doctest::Contains("particle 3 has a non-finite"), tilth::Error);
  }
}
