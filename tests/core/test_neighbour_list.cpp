// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <set>

#include "tilth/insertion.hpp"
#include "tilth/neighbour_list.hpp"

using tilth::Vec3;

TEST_SUITE("neighbour_list") {
  TEST_CASE("cell-grid list equals brute force on random polydisperse configurations") {
    tilth::Random random(12345);
    for (int trial = 0; trial < 20; ++trial) {
      const std::size_t n = 50 + static_cast<std::size_t>(random.uniform() * 700);
      const double box = 0.02 + random.uniform() * 0.1;
      const double extra = random.uniform() * 1e-3;
      std::vector<Vec3> position(n);
      std::vector<double> radius(n);
      for (std::size_t k = 0; k < n; ++k) {
        // Radii over a decade, and a flat slab in some trials to stress the grid's shape.
        radius[k] = 2e-4 + random.uniform() * 2.8e-3;
        position[k] = Vec3(random.uniform() * box, random.uniform() * box, (trial % 3 == 0 ? 0.05 : 1.0) * random.uniform() * box);
      }
      tilth::NeighbourList list;
      list.build(position, radius, extra);
      REQUIRE(list.row_start.size() == n + 1);
      std::set<std::pair<std::size_t, std::size_t>> found, expected;
      for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t s = list.row_start[i]; s < list.row_start[i + 1]; ++s) {
          CHECK(list.partner[s] > i);
          if (s > list.row_start[i]) CHECK(list.partner[s] > list.partner[s - 1]);
          found.emplace(i, list.partner[s]);
        }
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
          if ((position[i] - position[j]).norm() < radius[i] + radius[j] + extra) expected.emplace(i, j);
      CHECK(found == expected);
      CHECK(list.pair_count() == expected.size());
    }
  }

  TEST_CASE("empty and single-particle lists") {
    tilth::NeighbourList list;
    list.build({}, {}, 1e-3);
    CHECK(list.pair_count() == 0);
    list.build({Vec3::Zero()}, {1e-3}, 1e-3);
    CHECK(list.pair_count() == 0);
    CHECK(list.row_start.size() == 2);
  }
}
