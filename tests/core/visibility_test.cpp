#include "covsim/core/visibility.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "covsim/core/team.hpp"

namespace covsim {
namespace {

const SensingParams kSensing{6.0, kPi / 6.0};
const CoverageParams kCoverage{0.7, 0.3, 1.0};

TEST(Visibility, TheDiscHidesWhatLiesBehindIt) {
  const Eigen::Vector2d e(0, 0);
  const Disc d{{5, 0}, 1};
  EXPECT_FALSE(blocks(d, e, {3.9, 0}));  // in front
  EXPECT_TRUE(blocks(d, e, {4.5, 0}));   // inside
  EXPECT_TRUE(blocks(d, e, {9, 0}));     // behind
  EXPECT_TRUE(blocks(d, e, {9, 1.5}));   // behind, off axis but within the cone
  EXPECT_FALSE(blocks(d, e, {9, 3}));    // outside the cone
  EXPECT_FALSE(blocks(d, e, {-9, 0}));   // behind the camera
  EXPECT_TRUE(visible(e, {9, 0}, {}));
  EXPECT_FALSE(visible(e, {9, 0}, {Disc{{1, 7}, 1}, d}));
}

// Decided: a segment that only grazes the circle is not blocked (the disc is open), so a point
// exactly on a tangent ray is seen; just inside the tangent it is hidden.
TEST(Visibility, APointOnATangentRayIsSeen) {
  const Eigen::Vector2d e(0, 0);
  const Disc d{{5, 1}, 1};  // the x axis touches it at (5, 0)
  EXPECT_FALSE(blocks(d, e, {10, 0}));
  EXPECT_FALSE(blocks(d, e, {5, 0}));  // the tangent point itself
  EXPECT_TRUE(blocks(d, e, {10, 1e-3}));
  EXPECT_FALSE(blocks(d, e, {10, -1e-3}));
  // On the circle (not inside): seen.
  EXPECT_FALSE(blocks(d, e, {4, 1}));
}

TEST(Visibility, FromInsideADiscNothingIsSeen) {
  const Disc d{{5, 5}, 1};
  const Eigen::Vector2d e(5.5, 5);
  EXPECT_TRUE(blocks(d, e, {0, 0}));
  EXPECT_TRUE(blocks(d, e, {20, -3}));
  const Grid g = make_grid(Domain{0, 0, 10, 10}, 0.5);
  int i0 = 0, i1 = 0;
  ASSERT_TRUE(shadow_on_row(g, 3, 2, 15, e, d, i0, i1));
  EXPECT_EQ(i0, 2);
  EXPECT_EQ(i1, 15);
}

// shadow_on_row against blocks() for every cell of the rows lo..hi: the same cells, with discs
// of mixed radii seen from near and far, rows that cut the disc, its shadow or its edges.
void expect_rows_match(const Grid& g, const Eigen::Vector2d& e, const Disc& d, int& hidden_cells) {
  for (int iy = 0; iy < g.ny; ++iy) {
    for (const auto& [lo, hi] : {std::pair{0, g.nx - 1}, std::pair{g.nx / 3, 2 * g.nx / 3}}) {
      int i0 = 0, i1 = -1;
      const bool any = shadow_on_row(g, iy, lo, hi, e, d, i0, i1);
      for (int ix = lo; ix <= hi; ++ix) {
        const bool want = blocks(d, e, {g.centre_x(ix), g.centre_y(iy)});
        const bool got = any && ix >= i0 && ix <= i1;
        ASSERT_EQ(got, want) << "cell " << ix << " " << iy << " eye " << e.transpose() << " disc "
                             << d.centre.transpose() << " r " << d.radius;
        hidden_cells += want;
      }
    }
  }
}

TEST(Visibility, RowShadowsAreExactlyTheCellsThePredicateHides) {
  const Grid g = make_grid(Domain{-5, -5, 15, 15}, 0.1);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> up(-6.0, 16.0), ur(0.05, 3.0);
  int hidden = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Vector2d e(up(rng), up(rng));
    Disc d{{up(rng), up(rng)}, ur(rng)};
    if ((d.centre - e).norm() < d.radius && trial % 10 != 0) continue;
    expect_rows_match(g, e, d, hidden);
  }
  EXPECT_GT(hidden, 10000);
}

// Edge cells on purpose: tangent rays that run exactly along a row or a column of cell centres
// (grazed cells are seen), a camera on a cell centre, on the circle, and discs that span rows.
TEST(Visibility, RowShadowsAgreeOnTangentRowsAndColumns) {
  const Grid g = make_grid(Domain{0, 0, 10, 10}, 0.5);  // centres at k + 0.25, k + 0.75
  const Eigen::Vector2d e(0.25, 0.25);
  int hidden = 0;
  for (const Disc& d : {Disc{{5.25, 1.25}, 1.0}, Disc{{1.25, 5.25}, 1.0}, Disc{{5.25, 5.25}, 1.0},
                        Disc{{3.25, 0.25}, 0.5}, Disc{{1.25, 0.25}, 1.0}, Disc{{6, 3}, 2.5}}) {
    expect_rows_match(g, e, d, hidden);
  }
  // The x axis of cells (row 0) grazes the first disc: all of it is seen.
  int i0 = 0, i1 = 0;
  EXPECT_FALSE(shadow_on_row(g, 0, 0, g.nx - 1, e, Disc{{5.25, 1.25}, 1.0}, i0, i1));
  EXPECT_GT(hidden, 100);
}

TEST(Visibility, RunsAreTheSeenCellsOfTheRow) {
  const Grid g = make_grid(Domain{0, 0, 30, 30}, 0.05);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> up(0.0, 30.0), ur(0.2, 2.0);
  std::vector<std::pair<int, int>> runs;
  int split_rows = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Viewpoint v;
    v.eye = {up(rng), up(rng)};
    for (int k = 0; k < 6; ++k) v.discs.push_back({{up(rng), up(rng)}, ur(rng)});
    for (int iy = 0; iy < g.ny; iy += 7) {
      const int lo = static_cast<int>(up(rng) / 0.05) / 2, hi = lo + 300;
      v.visible_runs(g, iy, lo, hi, runs);
      std::vector<bool> seen(static_cast<std::size_t>(hi - lo + 1), false);
      int last_end = lo - 1;
      for (const auto& [start, count] : runs) {
        ASSERT_GT(count, 0);
        ASSERT_GT(start, last_end);  // left to right, disjoint, not adjacent
        last_end = start + count - 1;
        for (int ix = start; ix < start + count; ++ix)
          seen[static_cast<std::size_t>(ix - lo)] = true;
      }
      split_rows += runs.size() > 1;
      for (int ix = lo; ix <= hi; ++ix) {
        ASSERT_EQ(seen[static_cast<std::size_t>(ix - lo)],
                  visible(v.eye, {g.centre_x(ix), g.centre_y(iy)}, v.discs))
            << "cell " << ix << " " << iy;
      }
    }
  }
  EXPECT_GT(split_rows, 20);
}

// With occlusion, a cell behind an obstacle gets nothing from the agent whose camera it hides,
// in Q_i and in Q; cells beside the obstacle in the open get what the blind team gives them.
TEST(Visibility, TeamCoversOnlyWhatTheCameraSees) {
  const Grid g = make_grid(Domain{0, 0, 20, 20}, 0.05);
  const std::vector<Obstacle> obstacles{{{10, 10}, 1.0, 1.0}};
  const std::vector<Pose> poses{{6, 10, 0.0}};
  CoverageTeam blind(g, obstacles, 1, kSensing, kCoverage, LawMap::own);
  CoverageTeam occluded(g, obstacles, 1, kSensing, kCoverage, LawMap::own);
  occluded.set_occlusion(obstacles, {false, 0.4, 0.3}, OcclusionUse::footprint);
  for (int s = 0; s < 5; ++s) {
    blind.step(poses, 0.01, 1);
    occluded.step(poses, 0.01, 1);
  }
  const auto at = [&](const CoverageMap& m, double x, double y) {
    return m.at(static_cast<int>(x / g.h), static_cast<int>(y / g.h));
  };
  EXPECT_GT(at(blind.global_map(), 11.5, 10.02), 0.0f);
  EXPECT_EQ(at(occluded.global_map(), 11.5, 10.02), 0.0f);
  EXPECT_EQ(at(occluded.own_map(0), 11.5, 10.02), 0.0f);
  EXPECT_GT(at(occluded.global_map(), 8.5, 10.02), 0.0f);  // in front of it
  EXPECT_NEAR(at(occluded.global_map(), 11.5, 12.0), at(blind.global_map(), 11.5, 12.0), 1e-6);
  EXPECT_LT(occluded.sums(0).cells_visited, blind.sums(0).cells_visited);
  EXPECT_LT(occluded.sums(0).hS, blind.sums(0).hS);
  EXPECT_GT(occluded.sums(0).hS, 0.5 * blind.sums(0).hS);
  EXPECT_GE(occluded.global_map().uncovered_cells(), blind.global_map().uncovered_cells());
  EXPECT_EQ(occluded.viewpoint(0).discs.size(), 1u);
  EXPECT_NEAR(occluded.viewpoint(0).eye.x(), 6.3, 1e-12);
}

// With no disc within reach of any camera, occlusion changes no bit.
TEST(Visibility, TeamWithNothingInViewIsTheBlindTeam) {
  const Grid g = make_grid(Domain{0, 0, 30, 20}, 0.05);
  const std::vector<Obstacle> obstacles{{{28, 18}, 1.0, 1.0}};
  std::vector<Pose> poses{{4, 4, 0.3}, {12, 5, 1.0}};
  CoverageTeam blind(g, obstacles, 2, kSensing, kCoverage, LawMap::own);
  CoverageTeam occluded(g, obstacles, 2, kSensing, kCoverage, LawMap::own);
  occluded.set_occlusion(obstacles, {false, 0.4, 0.3}, OcclusionUse::footprint);
  for (int s = 0; s < 20; ++s) {
    blind.step(poses, 0.5, 1);
    occluded.step(poses, 0.5, 1);
    for (std::size_t i = 0; i < 2; ++i) {
      ASSERT_TRUE(occluded.viewpoint(i).discs.empty());
      EXPECT_EQ(blind.sums(i).a1, occluded.sums(i).a1);
      EXPECT_EQ(blind.sums(i).a2, occluded.sums(i).a2);
      poses[i].theta += 0.1;
    }
  }
  EXPECT_EQ(blind.global_map().values(), occluded.global_map().values());
}

// Robots' bodies hide too with robots set, never the agent's own body; the audit's seen map
// takes the blind increments on the seen cells only: never above Q, equal to the occluded
// team's Q where nothing reaches C* (the same increments, up to the runs' rounding of dx).
TEST(Visibility, RobotsHideAndTheAuditSeesWhatTheCamerasSaw) {
  const Grid g = make_grid(Domain{0, 0, 20, 20}, 0.05);
  const std::vector<Obstacle> obstacles{{{10, 6}, 1.0, 1.0}};
  const std::vector<Pose> poses{{6, 6, 0.0}, {9, 10, 0.0}, {12, 10, kPi}};
  const OcclusionParams op{true, 0.4, 0.3};
  CoverageTeam audit(g, obstacles, 3, kSensing, kCoverage, LawMap::own);
  audit.set_occlusion(obstacles, op, OcclusionUse::audit);
  CoverageTeam occluded(g, obstacles, 3, kSensing, kCoverage, LawMap::own);
  occluded.set_occlusion(obstacles, op, OcclusionUse::footprint);
  for (int s = 0; s < 3; ++s) {
    audit.step(poses, 0.01, 2);
    occluded.step(poses, 0.01, 2);
  }
  ASSERT_NE(audit.seen_map(), nullptr);
  EXPECT_EQ(occluded.seen_map(), nullptr);
  int own = 0, ahead = 0;  // robot 1's view: robot 2 in it, its own body not
  for (const Disc& d : audit.viewpoint(1).discs) {
    own += d.centre == poses[1].position();
    ahead += d.centre == poses[2].position() && d.radius == 0.4;
  }
  EXPECT_EQ(own, 0);
  EXPECT_EQ(ahead, 1);
  const std::vector<float>& q = audit.global_map().values();
  const std::vector<float>& seen = audit.seen_map()->values();
  const std::vector<float>& want = occluded.global_map().values();
  int hidden = 0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    ASSERT_LE(seen[k], q[k]);
    ASSERT_NEAR(seen[k], want[k], 1e-6f * (1.0f + want[k]));
    hidden += q[k] > 0.0f && seen[k] == 0.0f;
  }
  EXPECT_GT(hidden, 1000);
  // Behind robot 2 (from robot 1's camera) and behind the obstacle (robot 0's) nothing is seen.
  EXPECT_EQ(audit.seen_map()->at(static_cast<int>(14.0 / g.h), static_cast<int>(10.02 / g.h)), 0);
  EXPECT_EQ(audit.seen_map()->at(static_cast<int>(11.5 / g.h), static_cast<int>(6.02 / g.h)), 0);
  EXPECT_EQ(audit.unseen_covered_fraction(), 0.0);  // nothing reached C* yet
  // Long steps: the blind map covers the shadows too, the seen map does not.
  for (int s = 0; s < 10; ++s) audit.step(poses, 1.0, 1);
  EXPECT_GT(audit.unseen_covered_fraction(), 0.0);
  EXPECT_LT(audit.unseen_covered_fraction(), 0.05);
}

}  // namespace
}  // namespace covsim
