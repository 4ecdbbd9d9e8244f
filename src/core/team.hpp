// The coverage state of a team: each agent's own map Q_i (tiled: memory follows the area the
// agent has seen), the global map Q = sum Q_i (dense), and one fused footprint pass per agent
// per step.
#pragma once

#include <memory>
#include <vector>

#include "covsim/core/coverage_law.hpp"
#include "covsim/core/coverage_map.hpp"
#include "covsim/core/disc_grid.hpp"
#include "covsim/core/sensing.hpp"
#include "covsim/core/visibility.hpp"
#include "covsim/core/work_pool.hpp"

namespace covsim {

/// Which map law (11) integrates against: the agent's own Q_i (the paper) or Q = sum Q_j.
enum class LawMap { own, global };

/// What the cameras' occlusion does: footprint, a cell counts for an agent only where its camera
/// sees it (the law's integrals, Q_i, Q and the uncovered counts all take the visible footprint);
/// audit, the footprint stays occlusion-blind and a second global map takes the blind increments
/// of the cells the cameras saw, to measure what the blind model claims that no camera saw.
enum class OcclusionUse { footprint, audit };

class CoverageTeam {
 public:
  CoverageTeam(const Grid& g, const std::vector<Obstacle>& obstacles, std::size_t agents,
               const SensingParams& sp, const CoverageParams& cp, LawMap law_map,
               CoverageMap::Layout own_layout = CoverageMap::Layout::tiled);

  /// Evaluates every agent's footprint at its pose (law sums against Q(t)), then adds
  /// S dt to each Q_i and to Q. The passes run on `threads` threads (a pool kept from step
  /// to step); the result does not depend on the thread count.
  void step(const std::vector<Pose>& poses, double dt, int threads);

  /// From the next step on, the obstacles (and, with p.robots, the other agents' bodies) hide
  /// cells from each agent's camera, for `use`. An agent's camera sees from its position plus
  /// p.camera_ahead along its heading; its own body never hides anything.
  void set_occlusion(const std::vector<Obstacle>& obstacles, const OcclusionParams& p,
                     OcclusionUse use);
  /// The camera and the discs that may hide agent i's footprint at the last step (empty discs
  /// without occlusion).
  const Viewpoint& viewpoint(std::size_t i) const { return views_[i]; }
  /// Audit only (null otherwise): Q of the blind increments on the cells the cameras saw.
  const CoverageMap* seen_map() const { return seen_.get(); }
  /// Audit only: cells of D covered (Q >= C*) in the global map but not in seen_map(), as a
  /// fraction of D (0 without audit).
  double unseen_covered_fraction() const;

  std::size_t size() const { return own_.size(); }
  const FootprintSums& sums(std::size_t i) const { return sums_[i]; }
  const FootprintPatch& patch(std::size_t i) const { return patches_[i]; }
  /// Cells of agent i's footprint (S > 0) that are still uncovered in Q after the last step.
  std::int64_t uncovered_in_footprint(std::size_t i) const { return uncovered_[i]; }
  const CoverageMap& own_map(std::size_t i) const { return own_[i]; }
  /// Q = sum Q_i; tracks coverage only (E), not the error sums of the agents' maps.
  const CoverageMap& global_map() const { return global_; }
  const SensingParams& sensing() const { return sp_; }
  const CoverageParams& coverage() const { return cp_; }
  /// The map that law (11) of agent i integrates against.
  const CoverageMap& law_map(std::size_t i) const {
    return law_map_ == LawMap::own ? own_[i] : global_;
  }

 private:
  SensingParams sp_;
  CoverageParams cp_;
  LawMap law_map_;
  std::vector<CoverageMap> own_;
  CoverageMap global_;
  std::vector<FootprintPatch> patches_;
  std::vector<FootprintSums> sums_;
  std::vector<SliceSums> slices_;
  std::vector<std::int64_t> band_uncovered_, uncovered_;
  std::vector<int> band_order_;  ///< the bands in the order of the pool's items

  void order_bands(int ny);
  std::unique_ptr<WorkPool> pool_;

  void look(const std::vector<Pose>& poses);
  void deposit_seen();
  bool occlusion_ = false;
  OcclusionUse occlusion_use_ = OcclusionUse::footprint;
  OcclusionParams occlusion_params_;
  std::vector<Disc> obstacle_discs_;
  DiscGrid obstacle_grid_{1.0}, robot_grid_{1.0};
  std::vector<std::size_t> near_;
  std::vector<Eigen::Vector2d> positions_;
  std::vector<Viewpoint> views_;
  std::unique_ptr<CoverageMap> seen_;
  std::vector<FootprintPatch> seen_patches_;
};

}  // namespace covsim
