// The coverage control law (11) and the fused footprint pass that evaluates it.
#pragma once

#include <cstdint>

#include "covsim/core/command.hpp"
#include "covsim/core/coverage_map.hpp"
#include "covsim/core/geometry.hpp"
#include "covsim/core/sensing.hpp"
#include "covsim/core/visibility.hpp"

namespace covsim {

/// C* (dimensionless coverage level, 0.7 in the paper) and the gains of law (11).
struct CoverageParams {
  double c_star = 0.7;
  double k_u = 0.3;      ///< m^-1 s^-1 per unit of the u-integral
  double k_omega = 1.0;  ///< s^-1 per unit of the omega-integral
};

/// Footprint integrals at the start of a step, against the map the law uses.
/// For the disk (FootprintShape::disk), where dS/dtheta = 0, a2 is instead the gradient's normal
/// component, the integral of h'(C* - Q) (-dS/dx sin th + dS/dy cos th): (a1, a2) is then H&S's
/// integral of h' grad S in the robot's frame.
struct FootprintSums {
  double a1 = 0.0;  ///< integral of h'(C* - Q) (dS/dx cos th + dS/dy sin th), paper's a1
  double a2 = 0.0;  ///< integral of h'(C* - Q) dS/dtheta, paper's a2 (disk: see above)
  double hS = 0.0;  ///< integral of h'(C* - Q) S over the footprint
  std::int64_t cells_visited = 0;    ///< cells of the rows (their seen runs) that bound the sector
  std::int64_t cells_evaluated = 0;  ///< of those, in groups (disk: cells) not skipped as covered
  std::int64_t cells_inside = 0;     ///< of those, strictly inside the sector and in D
};

/// One pass over the cells that can lie inside the agent's sector: evaluates S and its
/// gradient at each cell centre, accumulates the law's integrals against Q(t) of `law_map`
/// (the agent's own map when null), adds S dt to the agent's own map `own` (the rectangle
/// rule over the step, with the footprint of the step's start pose) and records those
/// increments in `patch` for the global map. Groups of eight cells whose Q_i all reached C*
/// are skipped (nothing depends on Q_i beyond C*). Cells outside D contribute nothing, and cells
/// within one cell size of the apex are left out of a1 and a2 (the gradient's 1/rho
/// singularity there is integrable but the midpoint rule samples it badly).
/// With a viewpoint (sensing.occlusion), the pass visits only the cells its camera sees.
/// A disk footprint runs a scalar loop of its own, with the same outputs: it skips covered cells
/// one by one rather than in groups, and leaves out no cells near its centre (its gradient is
/// smooth there).
FootprintSums footprint_pass(const SensingParams& sp, const CoverageParams& cp, const Pose& q,
                             double dt, CoverageMap& own, const CoverageMap* law_map,
                             FootprintPatch& patch, const Viewpoint* view = nullptr);

/// The footprint's rows (row spans of the sector or disk, clipped to the grid) into `patch`. With a
/// viewpoint whose discs hide part of a row, the row goes in as its visible runs, left to right
/// (several patch rows of one iy): the footprint is then S times the visibility indicator, and
/// the pass a midpoint rule over the visible cells. The law's integrals (a1, a2, hS) take that
/// footprint as it stands at the step's pose: the motion of the shadow edges as the robot moves
/// (a boundary term of the derivative of S times the indicator) is neglected, as a midpoint rule
/// over the visible cells neglects it.
void plan_footprint(const SensingParams& sp, const Pose& q, const Grid& g, FootprintPatch& patch,
                    const Viewpoint* view = nullptr);

/// One slice of a pass: its share of the law's integrals and of the own map's sums.
struct SliceSums {
  FootprintSums law;
  double dh = 0.0, dhprime = 0.0;
  std::int64_t newly_covered = 0;
  std::int64_t global_newly_covered = 0;  ///< cells of `global` that reached C*
};
/// Rows [r0, r1) of a planned patch (CoverageTeam cuts them into fixed row bands): integrands
/// against Q(t) of `law_map` (own map when null), S dt into the patch and onto the values of `own`
/// and, when not null, of `global` (a coverage_only map: its count goes in with add_to_global).
/// Slices of one agent touch disjoint rows and may run concurrently; their sums go in with
/// add_slice.
SliceSums evaluate_rows(const SensingParams& sp, const CoverageParams& cp, const Pose& q, double dt,
                        CoverageMap& own, const CoverageMap* law_map, CoverageMap* global,
                        FootprintPatch& patch, std::size_t r0, std::size_t r1);
/// Adds a slice to the own map's sums and to the pass's total; call in slice order.
void add_slice(CoverageMap& own, const SliceSums& s, FootprintSums& total);
/// Adds a slice's count of newly covered cells to the global map it wrote.
void add_to_global(CoverageMap& global, const SliceSums& s);

/// The builds of the per-cell loop: sixteen AVX-512 lanes, eight AVX2 lanes, eight SSE2 lanes.
/// All give the same bits (the same IEEE operations in the same order per cell, no FMA, sums
/// in eight fixed lanes); `best` is the widest this CPU runs, the default.
enum class FootprintKernel { best, avx512, avx2, baseline };
/// Makes every later pass, on every thread, use build k; false (and no change) when this CPU
/// cannot run it. For tests and benchmarks: not to be called while a pass runs.
bool select_footprint_kernel(FootprintKernel k);

/// Law (11): u = k_u a1, omega = k_omega a2.
inline Command coverage_command(const CoverageParams& cp, const FootprintSums& s) {
  return {cp.k_u * s.a1, cp.k_omega * s.a2};
}

/// Cells of the patch's rows [r0, r1) (S > 0) whose value in `m` is below C*: does the
/// footprint touch uncovered area of m?
std::int64_t uncovered_in_patch(const CoverageMap& m, const FootprintPatch& p, std::size_t r0,
                                std::size_t r1);

}  // namespace covsim
