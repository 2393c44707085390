// SPDX-License-Identifier: MIT
// The shipped pouring scene runs to rest, and a run is reproducible bit for bit from its seed.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "support/contact_probe.hpp"
#include "support/engine_fixtures.hpp"
#include "tilth/scene.hpp"

namespace {
tilth::Scene pour_scene(const std::vector<std::string>& set = {}) {
  tilth::SceneOptions options;
  options.plugins = tilth::testing::build_tree_plugins();
  options.set = set;
  options.set.emplace_back("output.progress=false");
  return tilth::load_scene(std::filesystem::path(TILTH_SOURCE_DIR) / "examples" / "scenes" / "pour.yaml", options);
}
}  // namespace

TEST_SUITE("pour") {
  TEST_CASE("2,000 spheres poured into a cup come to rest, all inside, carried by the cup") {
    auto scene = pour_scene();
    auto& sim = *scene.simulation;
    const auto result = sim.run(scene.stop);
    CHECK(result.stop_reason == "max_speed");
    const auto& p = sim.particles();
    REQUIRE(p.size() == 2000);
    CHECK(p.max_speed() < 0.01);
    double weight = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      weight += p.mass[k] * 9.81;
      CHECK(std::hypot(p.position[k].x(), p.position[k].y()) < 0.03);
      CHECK(p.position[k].z() > 0.0);
    }
    // At rest, the cup carries the whole weight.
    const auto& cup = sim.geometry().at(sim.geometry_id("cup"));
    CHECK(-cup.force.z() == doctest::Approx(weight).epsilon(0.01));
    // A random close-ish packing: between 3 and 6 contacts per sphere.
    CHECK(sim.mean_coordination() > 3.0);
    CHECK(sim.mean_coordination() < 6.0);
  }

  TEST_CASE("the same seed gives the same run bit for bit; another seed another") {
    const std::vector<std::string> small = {"particles.0.count=300", "stop.end_time=0.08"};
    auto run = [&](std::uint64_t seed) {
      auto options = small;
      options.push_back("seed=" + std::to_string(seed));
      auto scene = pour_scene(options);
      (void)scene.simulation->run(scene.stop);
      return scene.simulation->particles().position;
    };
    const auto a = run(4), b = run(4), c = run(5);
    // Forces are summed per particle in a fixed order, so threads change nothing either.
    auto threaded = [&](int threads) {
      auto options = small;
      options.push_back("seed=4");
      tilth::SceneOptions scene_options;
      scene_options.plugins = tilth::testing::build_tree_plugins();
      scene_options.set = options;
      scene_options.set.emplace_back("output.progress=false");
      scene_options.threads = threads;
      auto scene = tilth::load_scene(std::filesystem::path(TILTH_SOURCE_DIR) / "examples" / "scenes" / "pour.yaml", scene_options);
      (void)scene.simulation->run(scene.stop);
      return scene.simulation->particles().position;
    };
    CHECK(threaded(2) == a);
    CHECK(threaded(3) == a);
    REQUIRE(a.size() == b.size());
    bool identical = true;
    for (std::size_t k = 0; k < a.size(); ++k) identical = identical && a[k] == b[k];
    CHECK(identical);
    CHECK(c != a);
  }
}

TEST_SUITE("particle sorting") {
  // With simulation.sort_particles the slots follow the cell grid at every rebuild. A pour
  // arrives in creation order, so slots really move; the run must still be the same for any
  // thread count, keep every particle (by id), and come to the same kind of rest.
  TEST_CASE("a sorted pour reorders the slots, keeps the ids, and is the same for any thread count") {
    auto run = [](int threads) {
      tilth::SceneOptions options;
      options.plugins = tilth::testing::build_tree_plugins();
      options.set = {"particles.0.count=300", "stop.end_time=0.12", "seed=4", "simulation.sort_particles=true", "output.progress=false"};
      options.threads = threads;
      auto scene = tilth::load_scene(std::filesystem::path(TILTH_SOURCE_DIR) / "examples" / "scenes" / "pour.yaml", options);
      (void)scene.simulation->run(scene.stop);
      return std::pair(scene.simulation->particles().id, scene.simulation->particles().position);
    };
    const auto [ids, positions] = run(1);
    REQUIRE(ids.size() == 300);
    CHECK_FALSE(std::is_sorted(ids.begin(), ids.end()));
    auto sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 0; k < sorted.size(); ++k) CHECK(sorted[k] == k);
    const auto [ids2, positions2] = run(2);
    CHECK(ids2 == ids);
    CHECK(positions2 == positions);
  }

  // Two spheres held pressed together while one is dragged sideways: the tangential spring
  // (the contact's history) grows step by step. Sorting, switched on mid-run, reverses their
  // slots at the next rebuild;
  // the pair keeps its orientation (the lower id's row) and its history, so every step is the
  // same bit for bit as without sorting. A lost or mirrored history would change the drag force.
  TEST_CASE("a contact keeps its history and orientation when sorting swaps the particles' slots") {
    auto run = [](bool sort) {
      tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.0);
      auto& sim = *world.simulation;
      sim.settings().skin = 2e-5;  // rebuilds every few steps as the dragged sphere moves
      const double r = 1.5e-3;
      // Created high, low, then a sphere far below that puts the grid's cell boundaries
      // between the two: the grid's order (z slowest) reverses the three slots.
      sim.add_particle({0.0, 0.0, 2.0 * r - 2e-5}, r, world.soil, {0.02, 0.0, 0.0});
      sim.add_particle({0.0, 0.0, 0.0}, r, world.soil);
      sim.add_particle({0.0, 0.0, -0.01}, r, world.soil);
      auto& p = sim.particles();
      for (std::size_t k = 0; k < 3; ++k) p.flags[k] = tilth::particle_fixed_translation | tilth::particle_fixed_rotation;
      std::vector<double> drag;
      for (int step = 0; step < 400; ++step) {
        if (step == 100) sim.settings().sort_particles = sort;  // the spring is loaded by now
        sim.step();
        const auto lower = static_cast<std::size_t>(std::find(p.id.begin(), p.id.end(), 1) - p.id.begin());  // the resting sphere
        drag.push_back(p.force[lower].x());
      }
      return std::pair(drag, p.id);
    };
    const auto [plain, plain_ids] = run(false);
    const auto [sorted, sorted_ids] = run(true);
    CHECK(plain_ids == std::vector<tilth::ParticleId>{0, 1, 2});
    CHECK(sorted_ids == std::vector<tilth::ParticleId>{2, 1, 0});
    CHECK(plain.back() > 0.0);          // dragged along +x by the spring (or sliding friction)
    CHECK(plain.back() > plain[10]);    // the spring grew: the history was carried
    CHECK(sorted == plain);
  }
}

TEST_SUITE("force summation") {
  // A thread that computes every contact of a particle adds them to it as it goes; the others'
  // are gathered from the pair arrays afterwards (always, with several particle materials).
  // Both add in slot order, so a bed of one material and the same bed split into two identical
  // materials settle the same bit for bit, on one thread (all summed as computed) and on two
  // (the particles near the threads' boundary gathered).
  TEST_CASE("forces summed as computed and gathered forces agree bit for bit") {
    auto settle = [](bool two_materials, int threads, bool sort) {
      tilth::testing::SoilWorld world({"hertz_mindlin", {}}, 0.5, 0.5, 0.05);
      auto& sim = *world.simulation;
      sim.settings().gravity = tilth::Vec3(0.0, 0.0, -9.81);
      sim.settings().threads = threads;
      sim.settings().sort_particles = sort;
      world.add_plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0});
      const double r = 1e-3;
      std::size_t k = 0;
      for (int z = 0; z < 6; ++z)
        for (int y = 0; y < 8; ++y)
          for (int x = 0; x < 8; ++x, ++k) {
            const tilth::Vec3 at(2.1 * r * x + 0.3 * r * (z % 2), 2.1 * r * y + 0.2 * r * (z % 3), r + 2.05 * r * z);
            sim.add_particle(at, r, two_materials && k % 2 == 1 ? world.wall : world.soil);
          }
      for (int step = 0; step < 1500; ++step) sim.step();
      CHECK(sim.contact_count() > 100);
      return sim.particles().position;
    };
    const auto one_material = settle(false, 1, false);
    CHECK(settle(true, 1, false) == one_material);
    CHECK(settle(false, 2, false) == one_material);
    CHECK(settle(true, 2, false) == one_material);
    const auto sorted = settle(false, 1, true);
    CHECK(settle(true, 2, true) == sorted);
    CHECK(settle(false, 2, true) == sorted);
  }
}
