#include "core/team.hpp"

namespace covsim {

namespace {
std::shared_ptr<const std::vector<std::uint8_t>> shared_mask(const Grid& g, const std::vector<Obstacle>& obs) {
  return std::make_shared<const std::vector<std::uint8_t>>(domain_mask(g, obs));
}
}  // namespace

CoverageTeam::CoverageTeam(const Grid& g, const std::vector<Obstacle>& obstacles, std::size_t agents,
                           const SensingParams& sp, const CoverageParams& cp, LawMap law_map)
    : sp_(sp), cp_(cp), law_map_(law_map),
      global_(g, shared_mask(g, obstacles), cp.c_star, CoverageMap::Tracking::coverage_only),
      patches_(agents), sums_(agents), slices_(agents * kPassSlices) {
  own_.reserve(agents);
  for (std::size_t i = 0; i < agents; ++i) own_.emplace_back(g, global_.shared_mask(), cp.c_star);
}

void CoverageTeam::step(const std::vector<Pose>& poses, double dt, int threads) {
  const int n = static_cast<int>(own_.size());
  const CoverageMap* law = law_map_ == LawMap::global ? &global_ : nullptr;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1)
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    plan_footprint(sp_, poses[k], global_.grid(), patches_[k]);
  }
  // Work items are (agent, slice). Each writes only its agent's rows of its own map and reads
  // Q(t) of the global one, so items are independent; their sums are combined in a fixed
  // order afterwards and the global map is written in agent order.
  const int items = n * kPassSlices;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1)
  for (int w = 0; w < items; ++w) {
    const auto k = static_cast<std::size_t>(w / kPassSlices);
    const auto [r0, r1] = slice_rows(patches_[k], w % kPassSlices);
    slices_[static_cast<std::size_t>(w)] = evaluate_rows(sp_, cp_, poses[k], dt, own_[k], law, patches_[k], r0, r1);
  }
  for (std::size_t k = 0; k < own_.size(); ++k) {
    sums_[k] = FootprintSums{};
    for (int s = 0; s < kPassSlices; ++s) {
      add_slice(own_[k], slices_[k * kPassSlices + static_cast<std::size_t>(s)], sums_[k]);
    }
  }
  global_.deposit_all(patches_, threads);
}

}  // namespace covsim
