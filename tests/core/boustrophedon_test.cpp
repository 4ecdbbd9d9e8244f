// The boustrophedon decomposition: its cells tile the free space exactly, split only at the
// slice's critical points, and their lanes stay in the cell and out of the discs.
#include "covsim/core/boustrophedon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace covsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Case {
  std::string name;
  Domain d;
  std::vector<Disc> discs;
};

std::vector<Case> cases() {
  return {
      {"one in the middle", {0.0, 0.0, 20.0, 10.0}, {{{10.0, 5.0}, 2.0}}},
      {"paper scene, inflated", {0.0, 0.0, 25.0, 25.0}, {{{15.0, 11.0}, 4.5}, {{5.0, 15.0}, 4.5}}},
      {"overlapping", {0.0, 0.0, 20.0, 12.0}, {{{8.0, 6.0}, 3.0}, {{11.0, 7.0}, 2.5}}},
      {"staggered", {0.0, 0.0, 20.0, 10.0}, {{{6.0, 3.0}, 2.0}, {{8.0, 7.0}, 2.0}}},
      {"across the edges", {-3.0, 2.0, 17.0, 14.0}, {{{4.0, 2.5}, 3.0}, {{17.0, 9.0}, 2.0}}},
      {"nested", {0.0, 0.0, 12.0, 12.0}, {{{6.0, 6.0}, 3.0}, {{6.5, 6.0}, 1.0}}},
  };
}

bool in_a_disc(const std::vector<Disc>& discs, const Eigen::Vector2d& p) {
  for (const Disc& c : discs)
    if ((p - c.centre).norm() < c.radius) return true;
  return false;
}

// Every point of a fine grid lies in exactly one cell if it is free and in none if it is in a
// disc, and the cells' areas add up to the free area: the grid's count within its precision,
// and the closed form where the discs lie inside D apart.
TEST(Boustrophedon, CellsTileTheFreeSpaceExactly) {
  const double h = 0.05;
  for (const Case& c : cases()) {
    const Decomposition dec = decompose(c.d, c.discs);
    ASSERT_EQ(dec.adjacent.size(), dec.cells.size()) << c.name;
    long free = 0, wrong = 0;
    for (double y = c.d.ymin + 0.5 * h; y < c.d.ymax; y += h) {
      for (double x = c.d.xmin + 0.5 * h; x < c.d.xmax; x += h) {
        const Eigen::Vector2d p(x, y);
        int in = 0;
        for (const Cell& cell : dec.cells) in += cell_contains(cell, c.discs, p) ? 1 : 0;
        const bool blocked = in_a_disc(c.discs, p);
        free += blocked ? 0 : 1;
        if (in != (blocked ? 0 : 1)) ++wrong;
      }
    }
    EXPECT_EQ(wrong, 0) << c.name;
    double area = 0.0;
    for (const Cell& cell : dec.cells) {
      EXPECT_GT(cell_area(cell, c.discs), 0.0) << c.name;
      area += cell_area(cell, c.discs);
    }
    // The grid misses at most about half a cell along every boundary.
    double perimeter = 2.0 * (c.d.width() + c.d.height());
    for (const Disc& disc : c.discs) perimeter += 2.0 * kPi * disc.radius;
    EXPECT_NEAR(area, static_cast<double>(free) * h * h, perimeter * h) << c.name;
  }
  const Case paper = cases()[1];
  double area = 0.0;
  for (const Cell& cell : decompose(paper.d, paper.discs).cells)
    area += cell_area(cell, paper.discs);
  EXPECT_NEAR(area, 25.0 * 25.0 - 2.0 * kPi * 4.5 * 4.5, 1e-9);
}

// One disc in the middle, the slice sweeping along x: a cell before it, one below and one
// above it between its extreme points, one after it; the walk goes below, round the far cell
// and back above.
TEST(Boustrophedon, OneDiscInTheMiddleGivesFourCells) {
  const Case c = cases()[0];
  const Decomposition dec = decompose(c.d, c.discs);
  ASSERT_EQ(dec.cells.size(), 4u);
  const Cell& left = dec.cells[0];
  const Cell& below = dec.cells[1];
  const Cell& above = dec.cells[2];
  const Cell& right = dec.cells[3];
  EXPECT_DOUBLE_EQ(left.x0(), 0.0);
  EXPECT_DOUBLE_EQ(left.x1(), 8.0);
  EXPECT_DOUBLE_EQ(below.x0(), 8.0);
  EXPECT_DOUBLE_EQ(below.x1(), 12.0);
  EXPECT_DOUBLE_EQ(above.x0(), 8.0);
  EXPECT_DOUBLE_EQ(above.x1(), 12.0);
  EXPECT_DOUBLE_EQ(right.x0(), 12.0);
  EXPECT_DOUBLE_EQ(right.x1(), 20.0);
  EXPECT_TRUE(cell_contains(below, c.discs, {10.0, 1.0}));
  EXPECT_TRUE(cell_contains(above, c.discs, {10.0, 9.0}));
  EXPECT_EQ(below.pieces.front().ceiling.disc, 0);
  EXPECT_FALSE(below.pieces.front().ceiling.upper);
  EXPECT_EQ(above.pieces.front().floor.disc, 0);
  EXPECT_TRUE(above.pieces.front().floor.upper);
  EXPECT_EQ(dec.adjacent[0], (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(dec.adjacent[1], (std::vector<std::size_t>{0, 3}));
  EXPECT_EQ(dec.adjacent[2], (std::vector<std::size_t>{0, 3}));
  EXPECT_EQ(dec.adjacent[3], (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(depth_first_order(dec), (std::vector<std::size_t>{0, 1, 3, 2}));
  EXPECT_NEAR(cell_area(below, c.discs) + cell_area(above, c.discs), 4.0 * 10.0 - kPi * 4.0, 1e-9);
}

// Cells end only where the slice's connectivity changes. Two staggered discs (x in [4, 8] and
// [6, 10]): the slice has 1, 2, 3, 2 and 1 intervals between the critical x = 4, 6, 8, 10, and
// the interval below the first disc runs on past x = 6 (the second disc starts above it), so
// 7 cells. Where a disc crosses D's edge the interval beside it changes its floor but not its
// connectivity: one cell, several pieces.
TEST(Boustrophedon, CellsSplitOnlyAtCriticalPoints) {
  const Case c = cases()[3];
  const Decomposition dec = decompose(c.d, c.discs);
  EXPECT_EQ(dec.cells.size(), 7u);
  const std::set<double> critical = {0.0, 4.0, 6.0, 8.0, 10.0, 20.0};
  for (const Cell& cell : dec.cells) {
    EXPECT_TRUE(critical.count(cell.x0())) << cell.x0();
    EXPECT_TRUE(critical.count(cell.x1())) << cell.x1();
  }
  // The cell under the first disc: from x = 4 to 8, under its lower arc throughout.
  const auto under = std::find_if(dec.cells.begin(), dec.cells.end(), [&](const Cell& cell) {
    return cell_contains(cell, c.discs, {6.0, 0.5});
  });
  ASSERT_NE(under, dec.cells.end());
  EXPECT_DOUBLE_EQ(under->x0(), 4.0);
  EXPECT_DOUBLE_EQ(under->x1(), 8.0);

  // A disc across D's lower edge, centre below it: D's edge, then its arc, then D's edge again
  // under one cell above it; no cell below it (the arc meets the edge: nothing free there).
  const Domain d{0.0, 0.0, 20.0, 10.0};
  const std::vector<Disc> low = {{{10.0, -1.0}, 3.0}};
  const Decomposition edge = decompose(d, low);
  ASSERT_EQ(edge.cells.size(), 1u);
  ASSERT_EQ(edge.cells[0].pieces.size(), 3u);
  EXPECT_EQ(edge.cells[0].pieces[1].floor.disc, 0);
  EXPECT_NEAR(edge.cells[0].pieces[1].x0, 10.0 - std::sqrt(8.0), 1e-12);
}

// Lanes stay in their cell, out of every disc and `wall` inside D; those that meet a disc end
// on its circle; no free point is farther than half a spacing across from a lane of its cell.
TEST(Boustrophedon, LanesEndAtTheDiscsAndNeverEnterThem) {
  const double spacing = 1.5, wall = 0.5;
  for (const Case& c : cases()) {
    const Decomposition dec = decompose(c.d, c.discs);
    int on_a_circle = 0;
    for (const Cell& cell : dec.cells) {
      const std::vector<Lane> lanes = cell_lanes(cell, c.discs, c.d, spacing, wall);
      for (const Lane& l : lanes) {
        ASSERT_LT(l.y0, l.y1) << c.name;
        EXPECT_GE(l.x, c.d.xmin + wall - 1e-12) << c.name;
        EXPECT_LE(l.x, c.d.xmax - wall + 1e-12) << c.name;
        EXPECT_GE(l.y0, c.d.ymin + wall - 1e-12) << c.name;
        EXPECT_LE(l.y1, c.d.ymax - wall + 1e-12) << c.name;
        for (int k = 0; k <= 200; ++k) {
          const Eigen::Vector2d p(l.x, l.y0 + (l.y1 - l.y0) * k / 200.0);
          for (const Disc& disc : c.discs)
            EXPECT_GE((p - disc.centre).norm(), disc.radius - 1e-9) << c.name;
        }
        for (const double y : {l.y0, l.y1})
          for (const Disc& disc : c.discs)
            on_a_circle +=
                std::abs((Eigen::Vector2d(l.x, y) - disc.centre).norm() - disc.radius) < 1e-9 ? 1
                                                                                              : 0;
      }
      for (std::size_t k = 1; k < lanes.size(); ++k)
        EXPECT_LE(lanes[k].x - lanes[k - 1].x, spacing + 1e-12) << c.name;
      // Away from D's edges (where the wall moves lanes), every slice of the cell has a lane
      // within half a spacing.
      for (double x = cell.x0(); x < cell.x1(); x += 0.05) {
        if (x < c.d.xmin + wall || x > c.d.xmax - wall || lanes.empty()) continue;
        double nearest = 1e9;
        for (const Lane& l : lanes) nearest = std::min(nearest, std::abs(l.x - x));
        EXPECT_LE(nearest, 0.5 * spacing + 1e-9) << c.name << " x " << x;
      }
    }
    if (!c.discs.empty()) {
      EXPECT_GT(on_a_circle, 0) << c.name;
    }
  }
}

TEST(Boustrophedon, ErrorsNameTheDisc) {
  try {
    decompose({0.0, 0.0, 10.0, 10.0}, {{{5.0, 5.0}, 1.0}, {{2.0, 2.0}, 0.0}});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "boustrophedon: disc 1 has radius 0.000000 m");
  }
}

}  // namespace
}  // namespace covsim
