// SPDX-License-Identifier: MIT
#pragma once
// Half neighbour list in compressed sparse rows, built from a cell grid: every pair (i, j),
// i < j, whose surfaces are closer than `extra` (m) appears once, in row i, rows and each
// row's partners in increasing slot order.
#include <cstdint>
#include <vector>

#include "tilth/types.hpp"

namespace tilth {

struct NeighbourList {
  std::vector<std::uint32_t> row_start;  // size n + 1
  std::vector<std::uint32_t> partner;    // slot j of each pair, row i = the row it is in
  [[nodiscard]] std::size_t pair_count() const { return partner.size(); }

  // Builds the list for spheres at `position` with `radius`, including pairs whose gap is
  // below `extra` (interaction range + skin).
  void build(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra);

 private:
  std::vector<std::uint32_t> cell_start_, cell_particles_, particle_cell_;
};

}  // namespace tilth
