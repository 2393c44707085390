// SPDX-License-Identifier: MIT
// A run that blows up (a time step far too large) stops with an error naming the particle,
// the step and the time, instead of running on with infinite or NaN positions.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "support/engine_fixtures.hpp"
#include "tilth/error.hpp"
#include "tilth/insertion.hpp"
#include "tilth/simulation.hpp"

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

// One 1 mm soil sphere on a plane of the wall material, and a material "tracer" that has no
// model with either.
struct TracerWorld {
  tilth::testing::SoilWorld world{{"hertz_mindlin", {}}, 0.5, 0.5, 0.0};
  tilth::MaterialId tracer;
  TracerWorld() {
    tilth::Material tracer_material = tilth::testing::seed_soil();
    tracer_material.name = "tracer";
    tracer = world.simulation->add_material(tracer_material);
    world.add_plane(tilth::Vec3::Zero(), tilth::Vec3::UnitZ());
    world.simulation->add_particle(tilth::Vec3(0, 0, 1e-3), 1e-3, world.soil);
  }
};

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
    TracerWorld setup;
    auto& world = setup.world;
    auto& sim = *world.simulation;
    const tilth::MaterialId tracer = setup.tracer;
    sim.step();
    // Before, the first contact of a tracer read an empty model entry.
    CHECK_THROWS_WITH_AS(sim.add_particle(tilth::Vec3(0, 0, 3e-3), 1e-3, tracer),
                         doctest::Contains("add_particle: no interaction is defined between materials 'tracer' and 'soil'"), tilth::Error);
    CHECK(sim.particles().size() == 1);
    sim.add_particle(tilth::Vec3(0, 0, 3e-3), 1e-3, world.soil);  // a material with its models joins as before
    sim.step();
  }

  TEST_CASE("a particle the time step does not hold for is refused after the first step") {
    tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    auto& sim = *world.simulation;
    // A material 100 times stiffer than the soil, with its models, but no particle at set-up.
    tilth::Material stiff_material = tilth::testing::seed_soil();
    stiff_material.name = "stiff";
    stiff_material.shear_modulus *= 100.0;
    const tilth::MaterialId stiff = sim.add_material(stiff_material);
    const tilth::Parameters parameters = tilth::testing::with_extra({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    for (const tilth::MaterialId other : {world.soil, world.wall, stiff}) sim.set_interaction(stiff, other, "hertz_mindlin", parameters);
    world.add_plane(tilth::Vec3::Zero(), tilth::Vec3::UnitZ());
    sim.add_particle(tilth::Vec3(0, 0, 1e-3), 1e-3, world.soil);
    sim.step();
    // The step was sized for 1 mm spheres of soil: a smaller one, or a stiff one, needs a shorter step.
    CHECK_THROWS_WITH_AS(sim.add_particle(tilth::Vec3(0, 0, 3e-3), 0.5e-3, world.soil),
                         doctest::Contains("add_particle: the time step"), tilth::Error);
    CHECK_THROWS_WITH_AS(sim.add_particle(tilth::Vec3(0, 0, 3e-3), 1e-3, stiff),
                         doctest::Contains("'soil' of radius 0.001 m and more; one of material 'stiff'"), tilth::Error);
    CHECK_THROWS_WITH_AS(sim.add_particle(tilth::Vec3(0, 0, 3e-3), std::numeric_limits<double>::infinity(), world.soil),
                         doctest::Contains("positive and finite"), tilth::Error);
    // So is a source declaring smaller radii.
    tilth::InsertionSettings pour;
    pour.region.lower = tilth::Vec3(-5e-3, -5e-3, 5e-3);
    pour.region.upper = tilth::Vec3(5e-3, 5e-3, 9e-3);
    pour.sizes = tilth::SizeDistribution::fixed(0.5e-3);
    pour.count = 3;
    CHECK_THROWS_WITH_AS(sim.add_source(tilth::make_insertion(pour, 3), world.soil), doctest::Contains("add_source: the time step"),
                         tilth::Error);
    CHECK(sim.particles().size() == 1);
    // The step holds for these: a larger sphere (the contact search widens its reach), one of the
    // wall's material (the soil's properties under another name), a source of the same sizes.
    sim.add_particle(tilth::Vec3(0, 0, 4e-3), 2e-3, world.soil);
    sim.add_particle(tilth::Vec3(0, 0, 7e-3), 1e-3, world.wall);
    pour.sizes = tilth::SizeDistribution::fixed(1e-3);
    sim.add_source(tilth::make_insertion(pour, 3), world.soil);
    sim.step(10);
    CHECK(sim.particles().size() == 6);
    // A radius shrunk through particles() is caught at the next step, before it is stepped.
    sim.particles().radius[0] = 0.4e-3;
    CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains("changed through particles(); the time step"), tilth::Error);
    CHECK(sim.step_count() == 11);
  }

  TEST_CASE("a fixed step is the caller's, as at set-up: a smaller particle joins under it") {
    tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    auto& sim = *world.simulation;
    world.add_plane(tilth::Vec3::Zero(), tilth::Vec3::UnitZ());
    sim.add_particle(tilth::Vec3(0, 0, 1e-3), 1e-3, world.soil);
    sim.initialise();
    const double sized = sim.time_step();
    CHECK(sim.time_step_needed(world.soil, 1e-3) == doctest::Approx(sized));  // the rule initialise() sized it by
    CHECK(sim.time_step_needed(world.soil, 0.5e-3) == doctest::Approx(0.5 * sized));  // Rayleigh: in proportion to R

    tilth::testing::SoilWorld fixed({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
    auto& short_step = *fixed.simulation;
    short_step.settings().time_step = 0.1 * sized;
    fixed.add_plane(tilth::Vec3::Zero(), tilth::Vec3::UnitZ());
    short_step.add_particle(tilth::Vec3(0, 0, 1e-3), 1e-3, fixed.soil);
    short_step.step();
    // Hertz-Mindlin sets no critical step of its own, so only the caller's fixed step limits.
    CHECK(short_step.time_step_needed(fixed.soil, 0.5e-3) >= short_step.time_step());
    short_step.add_particle(tilth::Vec3(0, 0, 4e-3), 0.5e-3, fixed.soil);
    short_step.step(10);  // the half-size sphere is set up for now: no refusal at the next step
    CHECK(short_step.particles().size() == 2);
  }

  TEST_CASE("a body given a material without models through geometry() is refused before it is stepped") {
    TracerWorld setup;
    auto& world = setup.world;
    auto& sim = *world.simulation;
    const tilth::MaterialId tracer = setup.tracer;
    sim.step();
    sim.geometry()[0].material = tracer;
    CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains("geometry 'plane0' at t = "), tilth::Error);
    CHECK_THROWS_WITH_AS(sim.add_particle(tilth::Vec3(0, 0, 4e-3), 1e-3, world.soil), doctest::Contains("'soil' and 'tracer'"),
                         tilth::Error);
  }

  TEST_CASE("a body an observer gives a material without models is refused after that observer") {
    TracerWorld setup;
    auto& world = setup.world;
    auto& sim = *world.simulation;
    const tilth::MaterialId tracer = setup.tracer;
    // A tool driver that, at step 3, puts the plane in a material no model covers.
    struct Driver : tilth::Observer {
      tilth::Simulation* driven;
      tilth::MaterialId material;
      Driver(tilth::Simulation* s, tilth::MaterialId m) : driven(s), material(m) {}
      void on_step(const tilth::Simulation& simulation) override {
        if (simulation.step_count() == 3) driven->geometry()[0].material = material;
      }
    };
    sim.add_observer(std::make_shared<Driver>(&sim, tracer));
    CHECK_THROWS_WITH_AS(sim.step(10), doctest::Contains("geometry 'plane0' at t = "), tilth::Error);
    CHECK(sim.step_count() == 3);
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
