// The coverage state of a team: each agent's own map Q_i (tiled: memory follows the area the
// agent has seen), the global map Q = sum Q_i (dense), and one fused footprint pass per agent
// per step.
#pragma once

#include <memory>
#include <vector>

#include "core/coverage_law.hpp"
#include "core/coverage_map.hpp"
#include "core/sensing.hpp"
#include "core/work_pool.hpp"

namespace covsim {

/// Which map law (11) integrates against: the agent's own Q_i (the paper) or Q = sum Q_j.
enum class LawMap { own, global };

class CoverageTeam {
 public:
  CoverageTeam(const Grid& g, const std::vector<Obstacle>& obstacles, std::size_t agents,
               const SensingParams& sp, const CoverageParams& cp, LawMap law_map);

  /// Evaluates every agent's footprint at its pose (law sums against Q(t)), then adds
  /// S dt to each Q_i and to Q. The passes run on `threads` threads (a pool kept from step
  /// to step); the result does not depend on the thread count.
  void step(const std::vector<Pose>& poses, double dt, int threads);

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
};

}  // namespace covsim
