// A coverage map Q over a grid on D, with the sums the controller and the supervisor need
// kept up to date incrementally (only footprint cells change in a step).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "covsim/core/geometry.hpp"

namespace covsim {

struct SensingParams;
struct CoverageParams;
struct FootprintSums;
struct FootprintPatch;
struct SliceSums;
class WorkPool;

/// Regular grid over D. Cell (ix, iy) is the square [xmin + ix h, xmin + (ix + 1) h) x
/// [ymin + iy h, ymin + (iy + 1) h); it is evaluated at its centre (xmin + (ix + 1/2) h, ...)
/// and stands for the area h^2. Cells whose centre lies inside an obstacle are not in D.
struct Grid {
  double xmin = 0.0;
  double ymin = 0.0;
  double h = 0.05;  ///< cell size, metres
  int nx = 0;
  int ny = 0;

  double cell_area() const { return h * h; }
  double centre_x(int ix) const { return xmin + (ix + 0.5) * h; }
  double centre_y(int iy) const { return ymin + (iy + 0.5) * h; }
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(ix);
  }
  /// The centre of cell k = index(ix, iy).
  Eigen::Vector2d centre(std::size_t k) const {
    const std::size_t n = static_cast<std::size_t>(nx);
    return {centre_x(static_cast<int>(k % n)), centre_y(static_cast<int>(k / n))};
  }
};

/// Grid of cell size h over D; D's sides must be multiples of h to within 1e-6 h.
Grid make_grid(const Domain& d, double h);

/// 1 for cells of D (centre outside every obstacle), 0 for obstacle cells.
std::vector<std::uint8_t> domain_mask(const Grid& g, const std::vector<Obstacle>& obstacles);

/// The increments S dt of one footprint, row by row: row k covers cells
/// (ix0[k] .. ix0[k] + count[k] - 1, iy[k]) and its values start at offset[k] in dq
/// (dq may be longer than the rows need: it is reused from step to step). Rows are sorted by
/// iy; with occlusion one iy may hold several rows, the runs its camera sees.
struct FootprintPatch {
  std::vector<int> iy, ix0, count, offset;
  std::vector<float> dq;

  void clear() {
    iy.clear();
    ix0.clear();
    count.clear();
    offset.clear();
  }
};

/// Q on a grid plus, for C* > 0, the sums over D of h(C* - Q), h'(C* - Q) and the number of
/// cells with Q < C*. h(w) = max(0, w)^3.
class CoverageMap {
 public:
  /// What the incremental sums cover: everything (an agent's map, whose e_i and e^_i the law
  /// and the logs use) or only the uncovered count (the global map, for E).
  enum class Tracking { errors, coverage_only };
  /// How Q is stored: one float a cell of the grid, or (an agent's map: it sees a small part
  /// of a large D) row by row, each row holding one span of whole kBlock-cell blocks that grows
  /// when a footprint first reaches past it. Rows stay contiguous, so the kernels run on them
  /// in place. A cell outside its row's span holds Q = 0; the sums count it so from the start.
  enum class Layout { dense, tiled };
  static constexpr int kBlock = 64;

  /// A tiled map must track errors (the global map, which the supervisor searches, stays dense).
  CoverageMap(const Grid& g, std::shared_ptr<const std::vector<std::uint8_t>> mask, double c_star,
              Tracking tracking = Tracking::errors, Layout layout = Layout::dense);

  const Grid& grid() const { return grid_; }
  double c_star() const { return c_star_; }
  /// Q of every cell, row-major (Grid::index). A tiled map fills a dense copy on each call:
  /// O(D) time and memory, for checks; pictures take to_dense().
  const std::vector<float>& values() const;
  /// Q of every cell, row-major, as a new vector.
  std::vector<float> to_dense() const;
  const std::vector<std::uint8_t>& mask() const { return *mask_; }
  const std::shared_ptr<const std::vector<std::uint8_t>>& shared_mask() const { return mask_; }
  float at(int ix, int iy) const {
    return layout_ == Layout::dense ? q_[grid_.index(ix, iy)] : tiled_at(ix, iy);
  }
  /// Cells a tiled map holds (4 bytes each); 0 for a dense map.
  std::size_t allocated_cells() const { return allocated_cells_; }

  /// Widens the spans of a tiled map's rows to hold the patch's cells. The footprint pass
  /// writes only cells held (its row bands run concurrently), so the team calls this first.
  void allocate(const FootprintPatch& p);

  /// Adds a footprint's increments; cells outside D carry none (footprint_pass zeroes them).
  void deposit(const FootprintPatch& p);
  /// Adds several footprints' increments, in order, on the pool's threads: the map is split
  /// into fixed row bands, so the result does not depend on the thread count.
  void deposit_all(const std::vector<FootprintPatch>& patches, WorkPool& pool);

  Tracking tracking() const { return tracking_; }
  /// e = integral over D of h(C* - Q), m^2 (spec eq. 6); 0 for a coverage_only map.
  double error() const { return sum_h_ * grid_.cell_area(); }
  /// Integral over D of h'(C* - Q), m^2; the S*-part of the Lyapunov-like error (8); 0 for a
  /// coverage_only map.
  double hprime_integral() const { return sum_hprime_ * grid_.cell_area(); }
  /// Cells of D with Q < C*, and their fraction of D: the normalised global error E.
  std::int64_t uncovered_cells() const { return uncovered_; }
  std::int64_t domain_cells() const { return domain_cells_; }
  double uncovered_fraction() const {
    return domain_cells_ > 0 ? static_cast<double>(uncovered_) / static_cast<double>(domain_cells_)
                             : 0.0;
  }
  /// Recomputes every sum from Q; the incremental sums must agree with it.
  void recompute_sums();

 private:
  // The fused pass integrates an agent's own map in place while it evaluates the law.
  friend SliceSums evaluate_rows(const SensingParams&, const CoverageParams&, const Pose&, double,
                                 CoverageMap&, const CoverageMap*, CoverageMap*, FootprintPatch&,
                                 std::size_t, std::size_t);
  friend void add_slice(CoverageMap&, const SliceSums&, FootprintSums&);
  friend void add_to_global(CoverageMap&, const SliceSums&);
  void add_to_sums(double dh, double dhprime, std::int64_t newly_covered) {
    sum_h_ += dh;
    sum_hprime_ += dhprime;
    uncovered_ -= newly_covered;
  }
  float tiled_at(int ix, int iy) const {
    const int k = ix - row_lo_[static_cast<std::size_t>(iy)];
    const std::vector<float>& row = rows_[static_cast<std::size_t>(iy)];
    return k >= 0 && k < static_cast<int>(row.size()) ? row[static_cast<std::size_t>(k)] : 0.0f;
  }
  /// Cell (ix, iy) of a tiled map, which must hold it.
  float* held(int ix, int iy) {
    return rows_[static_cast<std::size_t>(iy)].data() +
           (ix - row_lo_[static_cast<std::size_t>(iy)]);
  }
  /// Q of cells (ix0 .. ix0 + n - 1, iy) of a tiled map, held or not, into out.
  void read_row(int iy, int ix0, int n, float* out) const;

  Grid grid_;
  std::shared_ptr<const std::vector<std::uint8_t>> mask_;
  double c_star_;
  Tracking tracking_;
  double c_star_f_;  ///< C* as the single-precision kernel sees it, so both agree on 'covered'
  Layout layout_;
  std::vector<float> q_;  ///< dense layout
  // Tiled layout: row iy holds cells row_lo_[iy] .. row_lo_[iy] + rows_[iy].size() - 1.
  std::vector<std::int32_t> row_lo_;
  std::vector<std::vector<float>> rows_;
  std::size_t allocated_cells_ = 0;
  mutable std::vector<float> dense_copy_;
  double sum_h_ = 0.0;
  double sum_hprime_ = 0.0;
  std::int64_t uncovered_ = 0;
  std::int64_t domain_cells_ = 0;
};

}  // namespace covsim
