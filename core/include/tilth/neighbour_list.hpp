// SPDX-License-Identifier: MIT
#pragma once
// Half neighbour list in compressed sparse rows, built from a cell grid: every pair whose
// surfaces are closer than `extra` (m) appears once, in the row of its lower slot (or, given
// the particles' ids, of its lower id, so that a pair keeps its orientation, and its contact
// history its meaning, when slots are reordered); each row's partners in increasing slot order.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tilth/types.hpp"

namespace tilth {

struct NeighbourList {
  std::vector<std::uint32_t> row_start;  // size n + 1
  std::vector<std::uint32_t> partner;    // slot j of each pair, row i = the row it is in
  [[nodiscard]] std::size_t pair_count() const { return partner.size(); }

  // Builds the list for spheres at `position` with `radius`, including pairs whose gap is
  // below `extra` (interaction range + skin); with `id`, each pair in its lower id's row.
  void build(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra,
             const std::vector<ParticleId>* id = nullptr);

  // The same build in three parts, for a team of threads: prepare() bins the particles (one
  // thread); build_rows() fills the rows of one block of rows_per_block slots into its own
  // RowBlock, from any thread, blocks in any order, each caller with its own SearchCursor;
  // join() assembles the blocks in order. The list is the same as build()'s, bit for bit,
  // whoever built which block. The arguments of all three must be the same.
  static constexpr std::size_t rows_per_block = 256;
  struct RowBlock {
    std::vector<std::uint32_t> row_size;  // partners of each slot of the block
    std::vector<std::uint32_t> partner;
  };
  struct SearchCursor {
    std::vector<std::uint32_t> row, near_cells;
    std::size_t near_of = 0;                  // the compact cell near_cells is for (sparse grid)
    std::array<std::size_t, 9> row_cursor{};  // where the last search along each (dy, dz) row ended
  };
  // Returns the number of blocks.
  std::size_t prepare(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra);
  void build_rows(std::size_t block, const std::vector<Vec3>& position, const std::vector<double>& radius, double extra,
                  const std::vector<ParticleId>* id, SearchCursor& cursor, RowBlock& out) const;
  void join(const std::vector<RowBlock>& blocks);
  // The slots in the order of the grid's cells (x fastest, then y, then z; increasing inside a
  // cell): `order[k]` is the slot to put at k so that neighbours lie near each other.
  void cell_order(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra, std::vector<std::size_t>& order);

  // Whether the last build kept only the occupied cells (the scene's box would need more than
  // 8 cells per particle: a stream falling from a funnel onto a wide plate).
  [[nodiscard]] bool sparse() const { return sparse_; }

 private:
  // Sorts the particles into cells one interaction diameter wide: a dense grid when the box
  // holds at most 8 cells per particle, else only the occupied cells, sorted by their index
  // in the box (cells are never widened: wide cells make the distance tests grow as n^2).
  void bin(const std::vector<Vec3>& position, const std::vector<double>& radius, double extra);
  // The occupied cells (compact indices, increasing) next to compact cell c, c included.
  void sparse_neighbour_cells(std::size_t c, SearchCursor& cursor) const;
  std::array<std::size_t, 3> dims_{};
  bool sparse_ = false;
  // Dense: cell_start_ over every cell of the box. Sparse: over the occupied cells, whose box
  // indices are cell_index_ (increasing). particle_cell_ is a particle's cell in either.
  std::vector<std::uint32_t> cell_start_, cell_particles_, particle_cell_;
  std::vector<std::uint64_t> cell_index_;
};

}  // namespace tilth
