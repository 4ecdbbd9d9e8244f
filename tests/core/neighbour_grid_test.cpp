// NeighbourGrid: every point within `cell`, none beyond, in increasing index order, on both
// sides of the origin (negative cell indices).
#include "covsim/core/neighbour_grid.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <vector>

namespace covsim {
namespace {

using Indices = std::vector<std::size_t>;

Indices query(const NeighbourGrid& grid, std::size_t i) {
  Indices out;
  grid.neighbours(i, out);
  return out;
}

TEST(NeighbourGrid, NegativeCoordinates) {
  const std::vector<Eigen::Vector2d> points{{-5.2, -7.9}, {-5.9, -7.5}, {-3.0, -7.5}};
  NeighbourGrid grid(1.0);
  grid.build(points);
  EXPECT_EQ(query(grid, 0), (Indices{1}));
  EXPECT_EQ(query(grid, 1), (Indices{0}));
  EXPECT_EQ(query(grid, 2), Indices{});
}

TEST(NeighbourGrid, AcrossCellBordersAndTheOrigin) {
  // Each pair straddles a cell border (x = 0, y = 0, or both), 0.2 apart.
  const std::vector<Eigen::Vector2d> points{{-0.1, 5.5},  {0.1, 5.5}, {3.5, -0.1}, {3.5, 0.1},
                                            {-0.1, -0.1}, {0.1, 0.1}, {2.0, 2.0}};
  NeighbourGrid grid(1.0);
  grid.build(points);
  EXPECT_EQ(query(grid, 0), (Indices{1}));
  EXPECT_EQ(query(grid, 2), (Indices{3}));
  EXPECT_EQ(query(grid, 4), (Indices{5}));
  EXPECT_EQ(query(grid, 5), (Indices{4}));
  EXPECT_EQ(query(grid, 6), Indices{});
}

TEST(NeighbourGrid, RadiusIsInclusive) {
  const std::vector<Eigen::Vector2d> points{{-1.0, 0.0}, {0.5, 0.0}, {-2.0, 0.0}};
  NeighbourGrid grid(1.5);
  grid.build(points);
  EXPECT_EQ(query(grid, 0), (Indices{1, 2}));
  EXPECT_EQ(query(grid, 1), (Indices{0}));
}

TEST(NeighbourGrid, MatchesBruteForceSorted) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-12.0, 12.0);
  std::vector<Eigen::Vector2d> points(300);
  NeighbourGrid grid(1.3);
  // Twice: a rebuild over moved points must forget the old cells.
  for (int round = 0; round < 2; ++round) {
    for (auto& p : points) p = {coord(rng), coord(rng)};
    grid.build(points);
    for (std::size_t i = 0; i < points.size(); ++i) {
      Indices expected;
      for (std::size_t j = 0; j < points.size(); ++j) {
        if (j != i && (points[j] - points[i]).norm() <= grid.cell()) expected.push_back(j);
      }
      EXPECT_EQ(query(grid, i), expected) << "round " << round << ", point " << i;
    }
  }
}

}  // namespace
}  // namespace covsim
