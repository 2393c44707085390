// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <algorithm>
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

  TEST_CASE("a sparse scene (a pile, a falling stream, strays far out) keeps the occupied cells only, and the list equals brute force") {
    tilth::Random random(777);
    for (int trial = 0; trial < 6; ++trial) {
      std::vector<Vec3> position;
      std::vector<double> radius;
      auto add = [&](const Vec3& x) {
        position.push_back(x);
        radius.push_back(1.2e-3 + random.uniform() * 0.6e-3);
      };
      for (int k = 0; k < 400; ++k) add(Vec3(random.uniform() * 0.03, random.uniform() * 0.03, random.uniform() * 0.01));  // the pile
      for (int k = 0; k < 60; ++k) add(Vec3(0.015 + 2e-3 * random.uniform(), 0.015 + 2e-3 * random.uniform(), 0.01 + 0.3 * random.uniform()));
      for (int k = 0; k < 5; ++k) add(Vec3(1.0 + trial, -2.0, 0.5) + 3e-3 * Vec3(random.uniform(), random.uniform(), random.uniform()));
      add(Vec3(1e9, 0.0, 0.0));  // a stray past the clamped edge of the grid
      add(Vec3(1e9 + 1e-3, 0.0, 0.0));
      const std::size_t n = position.size();
      const double extra = 3e-4;
      tilth::NeighbourList list;
      list.build(position, radius, extra);
      CHECK(list.sparse());
      std::set<std::pair<std::size_t, std::size_t>> found, expected;
      for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t s = list.row_start[i]; s < list.row_start[i + 1]; ++s) found.emplace(i, list.partner[s]);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
          if ((position[i] - position[j]).norm() < radius[i] + radius[j] + extra) expected.emplace(i, j);
      CHECK(found == expected);
      CHECK(expected.count({n - 2, n - 1}) == 1);
      // The cell order is a permutation that keeps each cell's slots increasing.
      std::vector<std::size_t> order;
      list.cell_order(position, radius, extra, order);
      std::vector<std::size_t> sorted = order;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t k = 0; k < n; ++k) CHECK(sorted[k] == k);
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
