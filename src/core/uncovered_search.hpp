// The supervisor's search for uncovered points, at a cost that follows what it finds rather
// than D: the global map's cells in blocks, a block once seen without an uncovered cell never
// looked at again (Q only grows), and a cell's region measured only when it is a candidate.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "covsim/core/coverage_map.hpp"

namespace covsim {

class UncoveredSearch {
 public:
  /// Candidates are uncovered cells (in D, Q < C*) of 4-connected uncovered regions of at
  /// least `min_cells` cells: isolated specks left by the quadrature are not worth a trip.
  explicit UncoveredSearch(std::size_t min_cells)
      : min_cells_(std::max<std::size_t>(1, min_cells)) {}

  /// Starts a search on `global` as it is now; the answers hold until the map changes. The
  /// blocks seen covered are remembered while begin() gets the same map, whose Q only grows;
  /// another map (another address or grid) starts afresh, but a new map built at the address
  /// of the old one is not noticed: it takes a new UncoveredSearch.
  void begin(const CoverageMap& global);
  /// The first candidate cell, nearest to `from` first (ties by index), that `accept` takes;
  /// the same cell as sorting every candidate of D by (distance^2, index).
  std::optional<std::size_t> nearest(const Eigen::Vector2d& from,
                                     const std::function<bool(std::size_t)>& accept);
  /// Every candidate cell, in increasing index.
  void all(std::vector<std::size_t>& out);
  bool uncovered(std::size_t k) const;

 private:
  static constexpr int kBlock = 32;  ///< cells a block side
  bool candidate(std::size_t k, bool whole_region);
  /// Adds the uncovered cells of block (bx, by) to out; marks it done when it has none.
  void scan_block(int bx, int by, std::vector<std::size_t>& out);

  std::size_t min_cells_;
  const CoverageMap* map_ = nullptr;
  int bnx_ = 0, bny_ = 0;
  std::vector<std::uint8_t> block_done_;  ///< no uncovered cell left in the block, for good
  /// Per cell for this search: 0 unknown, 1 candidate, 2 not (covered or in a small region).
  std::vector<std::uint8_t> state_;
  std::vector<std::size_t> touched_, region_, stack_;
};

}  // namespace covsim
