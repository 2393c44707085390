// SPDX-License-Identifier: MIT
// The shipped pouring scene runs to rest, and a run is reproducible bit for bit from its seed.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "support/contact_probe.hpp"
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
