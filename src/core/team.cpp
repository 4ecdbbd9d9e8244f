#include "covsim/core/team.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace covsim {

namespace {
std::shared_ptr<const std::vector<std::uint8_t>> shared_mask(const Grid& g,
                                                             const std::vector<Obstacle>& obs) {
  return std::make_shared<const std::vector<std::uint8_t>>(domain_mask(g, obs));
}
}  // namespace

CoverageTeam::CoverageTeam(const Grid& g, const std::vector<Obstacle>& obstacles,
                           std::size_t agents, const SensingParams& sp, const CoverageParams& cp,
                           LawMap law_map, CoverageMap::Layout own_layout)
    : sp_(sp),
      cp_(cp),
      law_map_(law_map),
      global_(g, shared_mask(g, obstacles), cp.c_star, CoverageMap::Tracking::coverage_only),
      patches_(agents),
      sums_(agents),
      uncovered_(agents, 0),
      views_(agents) {
  // The sums of an empty map take a scan of D: done once, and copied with the (empty) map.
  own_.assign(agents, CoverageMap(g, global_.shared_mask(), cp.c_star,
                                  CoverageMap::Tracking::errors, own_layout));
}

namespace {

// The map is cut into fixed row bands; a band is the unit of parallel work.
constexpr int kBands = 16;

// Rows of p (sorted by iy) with iy in band b of a grid of ny rows.
std::pair<std::size_t, std::size_t> band_rows(const FootprintPatch& p, int b, int ny) {
  const int iy0 = b * ny / kBands, iy1 = (b + 1) * ny / kBands;
  const auto lo = std::lower_bound(p.iy.begin(), p.iy.end(), iy0);
  const auto hi = std::lower_bound(lo, p.iy.end(), iy1);
  return {static_cast<std::size_t>(lo - p.iy.begin()), static_cast<std::size_t>(hi - p.iy.begin())};
}

}  // namespace

// The bands in the order of the pool's items, so that each thread's share of the items holds
// about the same number of cells: the bands by decreasing cells, each given to the share that
// has the fewest so far and still has room (the shares' sizes are the pool's, t * 16 / T),
// each share's bands by decreasing cells, so that what other threads take from its end is
// small. The order decides only which thread runs a band, never a result.
void CoverageTeam::order_bands(int ny) {
  const int threads = pool_->threads();
  std::array<std::int64_t, kBands> cells{};
  for (const FootprintPatch& p : patches_) {
    for (int b = 0; b < kBands; ++b) {
      const auto [r0, r1] = band_rows(p, b, ny);
      for (std::size_t r = r0; r < r1; ++r) cells[static_cast<std::size_t>(b)] += p.count[r];
    }
  }
  std::array<int, kBands> by_cells{};
  for (int b = 0; b < kBands; ++b) by_cells[static_cast<std::size_t>(b)] = b;
  std::stable_sort(by_cells.begin(), by_cells.end(), [&](int a, int b) {
    return cells[static_cast<std::size_t>(a)] > cells[static_cast<std::size_t>(b)];
  });
  std::vector<std::vector<int>> share(static_cast<std::size_t>(threads));
  std::vector<std::int64_t> load(static_cast<std::size_t>(threads), 0);
  for (const int b : by_cells) {
    std::size_t best = share.size();
    for (std::size_t t = 0; t < share.size(); ++t) {
      const auto room = static_cast<std::size_t>((static_cast<int>(t) + 1) * kBands / threads -
                                                 static_cast<int>(t) * kBands / threads);
      if (share[t].size() < room && (best == share.size() || load[t] < load[best])) best = t;
    }
    share[best].push_back(b);
    load[best] += cells[static_cast<std::size_t>(b)];
  }
  band_order_.clear();
  for (const std::vector<int>& s : share) band_order_.insert(band_order_.end(), s.begin(), s.end());
}

void CoverageTeam::set_occlusion(const std::vector<Obstacle>& obstacles, const OcclusionParams& p,
                                 OcclusionUse use) {
  occlusion_ = true;
  occlusion_use_ = use;
  occlusion_params_ = p;
  obstacle_discs_.clear();
  std::vector<Eigen::Vector2d> centres;
  std::vector<double> radii;
  for (const Obstacle& o : obstacles) {
    obstacle_discs_.push_back({o.centre, o.radius});
    centres.push_back(o.centre);
    radii.push_back(o.radius);
  }
  // Pitched at the reach of a camera's view, so that its query visits 4 to 9 cells.
  const double reach = sp_.R + std::abs(p.camera_ahead);
  obstacle_grid_ = DiscGrid(reach);
  obstacle_grid_.build(centres, radii);
  robot_grid_ = DiscGrid(reach);
  if (use == OcclusionUse::audit) {
    seen_ = std::make_unique<CoverageMap>(global_.grid(), global_.shared_mask(), cp_.c_star,
                                          CoverageMap::Tracking::coverage_only);
    seen_patches_.resize(own_.size());
  } else {
    seen_.reset();
    seen_patches_.clear();
  }
}

// Each camera's position and the discs that may hide a cell of its footprint: those whose
// surface lies within R + |camera_ahead| of the camera (a footprint cell is no farther from it,
// and a disc farther off meets no segment to one).
void CoverageTeam::look(const std::vector<Pose>& poses) {
  const std::size_t n = own_.size();
  const OcclusionParams& p = occlusion_params_;
  const double reach = sp_.R + std::abs(p.camera_ahead);
  if (p.robots) {
    positions_.resize(n);
    for (std::size_t k = 0; k < n; ++k) positions_[k] = poses[k].position();
    robot_grid_.build(positions_, {}, p.body_radius);
  }
  for (std::size_t k = 0; k < n; ++k) {
    Viewpoint& v = views_[k];
    v.eye = poses[k].position() +
            p.camera_ahead * Eigen::Vector2d(std::cos(poses[k].theta), std::sin(poses[k].theta));
    v.discs.clear();
    obstacle_grid_.near(v.eye, reach, near_);
    for (const std::size_t j : near_) v.discs.push_back(obstacle_discs_[j]);
    if (!p.robots) continue;
    robot_grid_.near(v.eye, reach, near_);
    for (const std::size_t j : near_) {
      if (j != k) v.discs.push_back({positions_[j], p.body_radius});
    }
  }
}

// The blind patches' increments on the cells their cameras see, into the seen map.
void CoverageTeam::deposit_seen() {
  const Grid& g = global_.grid();
  std::vector<std::pair<int, int>> runs;
  for (std::size_t k = 0; k < own_.size(); ++k) {
    const FootprintPatch& blind = patches_[k];
    FootprintPatch& seen = seen_patches_[k];
    seen.clear();
    seen.dq.clear();
    for (std::size_t r = 0; r < blind.iy.size(); ++r) {
      const int ix0 = blind.ix0[r];
      views_[k].visible_runs(g, blind.iy[r], ix0, ix0 + blind.count[r] - 1, runs);
      for (const auto& [start, count] : runs) {
        seen.iy.push_back(blind.iy[r]);
        seen.ix0.push_back(start);
        seen.count.push_back(count);
        seen.offset.push_back(static_cast<int>(seen.dq.size()));
        const auto from = blind.dq.begin() + blind.offset[r] + (start - ix0);
        seen.dq.insert(seen.dq.end(), from, from + count);
      }
    }
  }
  seen_->deposit_all(seen_patches_, *pool_);
}

double CoverageTeam::unseen_covered_fraction() const {
  if (!seen_ || global_.domain_cells() == 0) return 0.0;
  const auto c = static_cast<float>(cp_.c_star);
  const std::vector<float>& q = global_.values();
  const std::vector<float>& seen = seen_->values();
  const std::vector<std::uint8_t>& mask = global_.mask();
  std::int64_t unseen = 0;
  for (std::size_t k = 0; k < q.size(); ++k) unseen += mask[k] && q[k] >= c && seen[k] < c;
  return static_cast<double>(unseen) / static_cast<double>(global_.domain_cells());
}

void CoverageTeam::step(const std::vector<Pose>& poses, double dt, int threads) {
  const std::size_t n = own_.size();
  const int ny = global_.grid().ny;
  if (occlusion_) look(poses);
  const bool occluded_footprints = occlusion_ && occlusion_use_ == OcclusionUse::footprint;
  // On the calling thread: a pass of its own would gain about 5 us on a quiet machine and lose
  // more where a busy core holds up one of its items.
  for (std::size_t k = 0; k < n; ++k) {
    plan_footprint(sp_, poses[k], global_.grid(), patches_[k],
                   occluded_footprints ? &views_[k] : nullptr);
    own_[k].allocate(patches_[k]);
  }
  if (!pool_ || pool_->threads() != threads) pool_ = std::make_unique<WorkPool>(threads);
  slices_.resize(n * kBands);
  const bool global_law = law_map_ == LawMap::global;
  order_bands(ny);
  // A band's work is every agent's rows in that band, agent after agent. Bands are disjoint,
  // so they run concurrently; within a band each cell of Q gets its increments in agent
  // order, whatever the thread count. With the global law, the passes read Q(t), so Q is
  // written only afterwards.
  // Once a band's Q is final, each footprint's uncovered cells in it are counted while the
  // band is still in cache (a count after the step would read every footprint again).
  band_uncovered_.assign(n * kBands, 0);
  auto count_band = [&](int b) {
    for (std::size_t k = 0; k < n; ++k) {
      const auto [r0, r1] = band_rows(patches_[k], b, ny);
      band_uncovered_[k * kBands + static_cast<std::size_t>(b)] =
          uncovered_in_patch(global_, patches_[k], r0, r1);
    }
  };
  pool_->run(kBands, [&](int item) {
    const int b = band_order_[static_cast<std::size_t>(item)];
    for (std::size_t k = 0; k < n; ++k) {
      const auto [r0, r1] = band_rows(patches_[k], b, ny);
      slices_[k * kBands + static_cast<std::size_t>(b)] =
          evaluate_rows(sp_, cp_, poses[k], dt, own_[k], global_law ? &global_ : nullptr,
                        global_law ? nullptr : &global_, patches_[k], r0, r1);
    }
    if (!global_law) count_band(b);
  });
  if (global_law) {
    global_.deposit_all(patches_, *pool_);
    pool_->run(kBands, [&](int item) { count_band(band_order_[static_cast<std::size_t>(item)]); });
  }
  uncovered_.assign(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    for (int b = 0; b < kBands; ++b)
      uncovered_[k] += band_uncovered_[k * kBands + static_cast<std::size_t>(b)];
  }
  for (std::size_t k = 0; k < n; ++k) {
    sums_[k] = FootprintSums{};
    for (int b = 0; b < kBands; ++b) {
      const SliceSums& slice = slices_[k * kBands + static_cast<std::size_t>(b)];
      add_slice(own_[k], slice, sums_[k]);
      add_to_global(global_, slice);
    }
  }
  if (seen_) deposit_seen();
}

}  // namespace covsim
