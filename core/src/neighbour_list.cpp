// SPDX-License-Identifier: MIT
#include "tilth/neighbour_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace tilth {

void NeighbourList::bin(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra) {
  const std::size_t n = position.size();
  Vec3 lower = position[0], upper = position[0];
  double max_radius = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    lower = lower.cwiseMin(position[k]);
    upper = upper.cwiseMax(position[k]);
    max_radius = std::max(max_radius, radius[k]);
  }
  // Cells one interaction diameter wide, so that partners lie in the 27 surrounding cells;
  // wider when the particles are sparse, so the grid stays within a few cells per particle.
  const Vec3 extent = upper - lower;
  double cell = std::max(2.0 * max_radius + extra, 1e-12);
  auto cells_for = [&](double size) {
    std::array<std::size_t, 3> count{};
    for (int d = 0; d < 3; ++d) count[d] = std::max<std::size_t>(1, static_cast<std::size_t>(extent[d] / size) + 1);
    return count;
  };
  auto& dims = dims_;
  dims = cells_for(cell);
  while (static_cast<double>(dims[0]) * static_cast<double>(dims[1]) * static_cast<double>(dims[2]) > 8.0 * static_cast<double>(n) + 64.0) {
    cell *= 1.5;
    dims = cells_for(cell);
  }
  const std::size_t cell_count = dims[0] * dims[1] * dims[2];
  auto coordinate = [&](double value, double low, std::size_t count) {
    return std::min(static_cast<std::size_t>((value - low) / cell), count - 1);
  };
  particle_cell_.resize(n);
  cell_start_.assign(cell_count + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const auto x = coordinate(position[k].x(), lower.x(), dims[0]);
    const auto y = coordinate(position[k].y(), lower.y(), dims[1]);
    const auto z = coordinate(position[k].z(), lower.z(), dims[2]);
    particle_cell_[k] = static_cast<std::uint32_t>((z * dims[1] + y) * dims[0] + x);
    ++cell_start_[particle_cell_[k] + 1];
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  // Counting sort into cells; slots stay increasing inside each cell.
  cell_particles_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t k = 0; k < n; ++k) cell_particles_[fill[particle_cell_[k]]++] = static_cast<std::uint32_t>(k);
}

void NeighbourList::cell_order(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra,
                               std::vector<std::size_t>& order) {
  order.resize(position.size());
  if (position.empty()) return;
  bin(position, radius, extra);
  std::copy(cell_particles_.begin(), cell_particles_.end(), order.begin());
}

void NeighbourList::build(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra,
                          const std::vector<ParticleId>* id) {
  const std::size_t n = position.size();
  row_start.assign(n + 1, 0);
  partner.clear();
  if (n == 0) return;
  bin(position, radius, extra);
  const auto& dims = dims_;
  std::vector<std::uint32_t> row;
  for (std::size_t i = 0; i < n; ++i) {
    row.clear();
    const std::size_t c = particle_cell_[i];
    const std::size_t cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
    for (std::size_t z = cz > 0 ? cz - 1 : 0; z <= std::min(cz + 1, dims[2] - 1); ++z)
      for (std::size_t y = cy > 0 ? cy - 1 : 0; y <= std::min(cy + 1, dims[1] - 1); ++y)
        for (std::size_t x = cx > 0 ? cx - 1 : 0; x <= std::min(cx + 1, dims[0] - 1); ++x) {
          const std::size_t neighbour_cell = (z * dims[1] + y) * dims[0] + x;
          for (std::uint32_t s = cell_start_[neighbour_cell]; s < cell_start_[neighbour_cell + 1]; ++s) {
            const std::uint32_t j = cell_particles_[s];
            if (id != nullptr ? (*id)[j] <= (*id)[i] : j <= i) continue;
            const double reach = radius[i] + radius[j] + extra;
            if ((position[i] - position[j]).squaredNorm() < reach * reach) row.push_back(j);
          }
        }
    std::sort(row.begin(), row.end());
    partner.insert(partner.end(), row.begin(), row.end());
    row_start[i + 1] = static_cast<std::uint32_t>(partner.size());
  }
}

}  // namespace tilth
