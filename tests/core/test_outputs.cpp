// SPDX-License-Identifier: MIT
// Output files: a failed write is an error, never a silently truncated file.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/engine_fixtures.hpp"
#include "tilth/error.hpp"
#include "tilth/observers.hpp"

namespace fs = std::filesystem;

TEST_SUITE("outputs") {
  TEST_CASE("the geometry force writer throws when its writes fail") {
    if (!fs::exists("/dev/full")) return;  // the device that fails every write with ENOSPC
    tilth::Simulation sim(tilth::testing::build_tree_plugins());
    tilth::GeometryForceWriter writer("/dev/full", 1e-3);
    CHECK_THROWS_WITH_AS(writer.on_start(sim), doctest::Contains("writing /dev/full failed"), tilth::Error);
  }

  TEST_CASE("write_atomically replaces the file whole, or names what it could not write") {
    const fs::path directory = fs::path(TILTH_TEST_BINARY_DIR) / "scratch" / "atomic";
    fs::remove_all(directory);
    fs::create_directories(directory);
    const fs::path file = directory / "summary.yaml";
    tilth::write_atomically(file, "steps: 1\n");
    tilth::write_atomically(file, "steps: 2\n");
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    CHECK(text.str() == "steps: 2\n");
    CHECK_FALSE(fs::exists(directory / "summary.yaml.part"));
    CHECK_THROWS_WITH_AS(tilth::write_atomically(directory / "missing" / "summary.yaml", "x"), doctest::Contains("cannot write"),
                         tilth::Error);
  }
}
