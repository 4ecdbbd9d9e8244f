#include "core/team.hpp"

namespace covsim {

namespace {
std::shared_ptr<const std::vector<std::uint8_t>> shared_mask(const Grid& g, const std::vector<Obstacle>& obs) {
  return std::make_shared<const std::vector<std::uint8_t>>(domain_mask(g, obs));
}
}  // namespace

CoverageTeam::CoverageTeam(const Grid& g, const std::vector<Obstacle>& obstacles, std::size_t agents,
                           const SensingParams& sp, const CoverageParams& cp, LawMap law_map)
    : sp_(sp), cp_(cp), law_map_(law_map), global_(g, shared_mask(g, obstacles), cp.c_star),
      patches_(agents), sums_(agents) {
  own_.reserve(agents);
  for (std::size_t i = 0; i < agents; ++i) own_.emplace_back(g, global_.shared_mask(), cp.c_star);
}

void CoverageTeam::step(const std::vector<Pose>& poses, double dt, int threads) {
  const int n = static_cast<int>(own_.size());
  // Each pass writes only its own agent's map and reads Q(t) of the global one, so agents
  // are independent. The global map is written afterwards in agent order.
  const CoverageMap* law = law_map_ == LawMap::global ? &global_ : nullptr;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1)
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    sums_[k] = footprint_pass(sp_, cp_, poses[k], dt, own_[k], law, patches_[k]);
  }
  for (std::size_t i = 0; i < own_.size(); ++i) global_.deposit(patches_[i]);
}

}  // namespace covsim
