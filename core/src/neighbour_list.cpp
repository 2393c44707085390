// SPDX-License-Identifier: MIT
#include "tilth/neighbour_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "tilth/error.hpp"
#include "vector_growth.hpp"

namespace tilth {

void NeighbourList::bin(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra) {
  const std::size_t n = position.size();
  Vec3 lower = position[0], upper = position[0];
  double max_radius = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    // A NaN or infinite coordinate has no cell (the cast to an index would be undefined).
    if (!position[k].allFinite())
      throw Error(fmt::format("neighbour list: particle slot {} has a non-finite position ({}, {}, {})", k, position[k].x(),
                              position[k].y(), position[k].z()));
    lower = lower.cwiseMin(position[k]);
    upper = upper.cwiseMax(position[k]);
    max_radius = std::max(max_radius, radius[k]);
  }
  // Cells one interaction diameter wide, so that partners lie in the 27 surrounding cells. A
  // coordinate past 2^20 cells is clamped to the last: particles that far out share a cell,
  // which is still correct (partners are in the same or the next cell), only slower.
  const double cell = std::max(2.0 * max_radius + extra, 1e-12);
  constexpr std::size_t max_cells_per_axis = std::size_t{1} << 20;
  auto& dims = dims_;
  for (int d = 0; d < 3; ++d)
    dims[d] = std::clamp<std::size_t>(static_cast<std::size_t>(std::min((upper[d] - lower[d]) / cell, 1e15)) + 1, 1, max_cells_per_axis);
  auto box_index = [&](const Vec3& x) {
    std::uint64_t index = 0;
    for (int d = 2; d >= 0; --d)
      index = index * dims[d] + std::min(static_cast<std::size_t>((x[d] - lower[d]) / cell), dims[d] - 1);
    return index;
  };
  const double box_cells = static_cast<double>(dims[0]) * static_cast<double>(dims[1]) * static_cast<double>(dims[2]);
  sparse_ = box_cells > 8.0 * static_cast<double>(n) + 64.0;
  particle_cell_.resize(n);
  cell_particles_.resize(n);
  if (!sparse_) {
    const auto cell_count = static_cast<std::size_t>(box_cells);
    cell_start_.assign(cell_count + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      particle_cell_[k] = static_cast<std::uint32_t>(box_index(position[k]));
      ++cell_start_[particle_cell_[k] + 1];
    }
    for (std::size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
    // Counting sort into cells; slots stay increasing inside each cell.
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k) cell_particles_[fill[particle_cell_[k]]++] = static_cast<std::uint32_t>(k);
    return;
  }
  // Sparse: sort (box index, slot) and number the occupied cells in that order.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t k = 0; k < n; ++k) keyed[k] = {box_index(position[k]), static_cast<std::uint32_t>(k)};
  std::sort(keyed.begin(), keyed.end());
  cell_index_.clear();
  cell_start_.clear();
  for (std::size_t s = 0; s < n; ++s) {
    if (s == 0 || keyed[s].first != keyed[s - 1].first) {
      cell_index_.push_back(keyed[s].first);
      cell_start_.push_back(static_cast<std::uint32_t>(s));
    }
    cell_particles_[s] = keyed[s].second;
    particle_cell_[keyed[s].second] = static_cast<std::uint32_t>(cell_index_.size() - 1);
  }
  cell_start_.push_back(static_cast<std::uint32_t>(n));
}

void NeighbourList::sparse_neighbour_cells(std::size_t c, SearchCursor& cursor) const {
  auto& cells = cursor.near_cells;
  cells.clear();
  const auto& dims = dims_;
  const std::uint64_t index = cell_index_[c];
  const std::uint64_t cx = index % dims[0], cy = (index / dims[0]) % dims[1], cz = index / (dims[0] * dims[1]);
  const std::size_t occupied = cell_index_.size();
  for (std::uint64_t z = cz > 0 ? cz - 1 : 0; z <= std::min<std::uint64_t>(cz + 1, dims[2] - 1); ++z)
    for (std::uint64_t y = cy > 0 ? cy - 1 : 0; y <= std::min<std::uint64_t>(cy + 1, dims[1] - 1); ++y) {
      // The three cells along x are consecutive box indices: one search per (y, z), from where
      // the same row's search ended for the previous cell (cells come in increasing order when
      // the slots follow the grid), galloping forward, or from the start when they do not.
      const std::uint64_t row = (z * dims[1] + y) * dims[0];
      const std::uint64_t first = row + (cx > 0 ? cx - 1 : 0), last = row + std::min<std::uint64_t>(cx + 1, dims[0] - 1);
      std::size_t& at = cursor.row_cursor[static_cast<std::size_t>((z + 1 - cz) * 3 + (y + 1 - cy))];
      if (at > occupied || (at > 0 && cell_index_[at - 1] >= first)) at = 0;
      std::size_t low = at, high = at, stride = 1;
      while (high < occupied && cell_index_[high] < first) {
        low = high + 1;
        high += stride;
        stride *= 2;
      }
      high = std::min(high, occupied);
      at = static_cast<std::size_t>(std::lower_bound(cell_index_.begin() + static_cast<std::ptrdiff_t>(low), cell_index_.begin() + static_cast<std::ptrdiff_t>(high), first) -
                                    cell_index_.begin());
      for (std::size_t k = at; k < occupied && cell_index_[k] <= last; ++k) cells.push_back(static_cast<std::uint32_t>(k));
    }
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
  const std::size_t blocks = prepare(position, radius, extra);
  std::vector<RowBlock> rows(blocks);
  SearchCursor cursor;
  for (std::size_t b = 0; b < blocks; ++b) build_rows(b, position, radius, extra, id, cursor, rows[b]);
  join(rows);
}

std::size_t NeighbourList::prepare(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra) {
  const std::size_t n = position.size();
  row_start.assign(n + 1, 0);
  partner.clear();
  if (n == 0) return 0;
  bin(position, radius, extra);
  return (n + rows_per_block - 1) / rows_per_block;
}

void NeighbourList::build_rows(std::size_t block, const std::vector<Vec3>& position, const std::vector<double>& radius, double extra,
                               const std::vector<ParticleId>* id, SearchCursor& cursor, RowBlock& out) const {
  const std::size_t n = position.size();
  const std::size_t begin = block * rows_per_block, end = std::min(n, begin + rows_per_block);
  out.row_size.assign(end - begin, 0);
  out.partner.clear();
  const auto& dims = dims_;
  auto& row = cursor.row;
  cursor.near_of = std::numeric_limits<std::size_t>::max();
  cursor.row_cursor.fill(0);
  for (std::size_t i = begin; i < end; ++i) {
    std::size_t found = 0;  // partners in row[0, found)
    const std::size_t c = particle_cell_[i];
    // Both tests of a candidate decide about half the time which way they go, so neither is a
    // branch: every candidate is written at row[found], and found advances when it passes.
    auto test_cell = [&](std::size_t neighbour_cell) {
      const std::uint32_t first = cell_start_[neighbour_cell], last = cell_start_[neighbour_cell + 1];
      if (row.size() < found + (last - first)) row.resize(2 * (found + (last - first)));
      for (std::uint32_t s = first; s < last; ++s) {
        const std::uint32_t j = cell_particles_[s];
        const bool after = id != nullptr ? (*id)[j] > (*id)[i] : j > i;
        const double reach = radius[i] + radius[j] + extra;
        const bool near = (position[i] - position[j]).squaredNorm() < reach * reach;
        row[found] = j;
        found += static_cast<std::size_t>(after & near);
      }
    };
    if (sparse_) {
      if (c != cursor.near_of) sparse_neighbour_cells(c, cursor), cursor.near_of = c;  // slots sorted by cell share it
      for (const std::uint32_t neighbour_cell : cursor.near_cells) test_cell(neighbour_cell);
    } else {
      const std::size_t cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
      for (std::size_t z = cz > 0 ? cz - 1 : 0; z <= std::min(cz + 1, dims[2] - 1); ++z)
        for (std::size_t y = cy > 0 ? cy - 1 : 0; y <= std::min(cy + 1, dims[1] - 1); ++y)
          for (std::size_t x = cx > 0 ? cx - 1 : 0; x <= std::min(cx + 1, dims[0] - 1); ++x) test_cell((z * dims[1] + y) * dims[0] + x);
    }
    const auto row_end = row.begin() + static_cast<std::ptrdiff_t>(found);
    std::sort(row.begin(), row_end);
    out.partner.insert(out.partner.end(), row.begin(), row_end);
    out.row_size[i - begin] = static_cast<std::uint32_t>(found);
  }
}

void NeighbourList::join(const std::vector<RowBlock>& blocks) {
  std::size_t pairs = 0;
  for (const RowBlock& b : blocks) pairs += b.partner.size();
  detail::reserve_with_headroom(partner, pairs);
  partner.resize(pairs);
  std::size_t slot = 0, at = 0;
  for (const RowBlock& b : blocks) {
    std::copy(b.partner.begin(), b.partner.end(), partner.begin() + static_cast<std::ptrdiff_t>(at));
    for (const std::uint32_t size : b.row_size) {
      at += size;
      row_start[++slot] = static_cast<std::uint32_t>(at);
    }
  }
}

}  // namespace tilth
