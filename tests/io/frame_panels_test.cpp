#include "covsim/io/frame_panels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

using namespace covsim;

namespace {

BgrImage solid(int w, int h, std::uint8_t b, std::uint8_t g, std::uint8_t r) {
  BgrImage img{w, h, {}};
  img.pixels.resize(img.value_count());
  for (std::size_t i = 0; i < img.pixels.size(); i += 3) {
    img.pixels[i] = b;
    img.pixels[i + 1] = g;
    img.pixels[i + 2] = r;
  }
  return img;
}

const std::uint8_t* at(const BgrImage& img, int x, int y) {
  return img.pixels.data() + (static_cast<std::size_t>(y) * img.width + x) * 3;
}

MosaicText text_for(std::size_t n) {
  MosaicText t;
  for (std::size_t i = 0; i < n; ++i) {
    t.labels.push_back("robot " + std::to_string(i));
    t.colours.emplace_back(0.1f, 0.2f, 0.9f);
  }
  t.caption = "t = 1.0 s";
  t.legend = {"a key"};
  return t;
}

}  // namespace

TEST(MosaicLayout, LeavesNoWholeRowEmptyAndStaysWithinThreeToOne) {
  for (std::size_t n = 1; n <= 64; ++n) {
    const MosaicLayout l = mosaic_layout(n, 320, 240);
    ASSERT_GE(static_cast<std::size_t>(l.cols * l.rows), n) << n;
    EXPECT_LT(static_cast<std::size_t>((l.rows - 1) * l.cols), n) << n << ": a row of legend only";
    const double aspect = static_cast<double>(l.width) / (l.height - l.caption);
    if (n > 1) {
      EXPECT_LE(aspect, 3.0 + 1e-9) << n;
    }
    EXPECT_EQ(l.width, l.cols * (320 + 2 * l.border));
    EXPECT_EQ(l.height, l.rows * (240 + 2 * l.border) + l.caption);
  }
  // Four and six fill their grids; five leaves one cell, for the legend.
  EXPECT_EQ(mosaic_layout(4, 320, 240).cols * mosaic_layout(4, 320, 240).rows, 4);
  EXPECT_EQ(mosaic_layout(6, 320, 240).cols * mosaic_layout(6, 320, 240).rows, 6);
  EXPECT_EQ(mosaic_layout(5, 320, 240).cols * mosaic_layout(5, 320, 240).rows, 6);
}

TEST(MosaicLayout, BadSizesAreErrors) {
  EXPECT_THROW(mosaic_layout(0, 320, 240), std::invalid_argument);
  EXPECT_THROW(mosaic_layout(3, 0, 240), std::invalid_argument);
  EXPECT_THROW(mosaic_layout(3, 320, -1), std::invalid_argument);
}

TEST(LabelledMosaic, EachTileSitsInItsCellInsideItsBorder) {
  const BgrImage a = solid(64, 48, 0, 0, 200), b = solid(64, 48, 0, 200, 0),
                 c = solid(64, 48, 200, 0, 0);
  BgrImage out;
  labelled_mosaic({&a, &b, &c}, text_for(3), out);
  const MosaicLayout l = mosaic_layout(3, 64, 48);
  ASSERT_EQ(out.width, l.width);
  ASSERT_EQ(out.height, l.height);
  const int cw = 64 + 2 * l.border, ch = 48 + 2 * l.border;
  // The bottom-right pixel of each tile (clear of its label) is the tile's own colour.
  const BgrImage* tiles[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    const int x = (i % l.cols) * cw + l.border + 60, y = (i / l.cols) * ch + l.border + 45;
    const std::uint8_t* p = at(out, x, y);
    const std::uint8_t* q = tiles[i]->pixels.data();
    EXPECT_EQ(p[0], q[0]) << i;
    EXPECT_EQ(p[1], q[1]) << i;
    EXPECT_EQ(p[2], q[2]) << i;
    // The border has the tile's colour (RGB 0.1, 0.2, 0.9 -> BGR 230, 51, 26).
    const std::uint8_t* border = at(out, (i % l.cols) * cw, (i / l.cols) * ch + ch / 2);
    EXPECT_NEAR(border[0], 230, 1) << i;
    EXPECT_NEAR(border[2], 26, 1) << i;
  }
}

TEST(LabelledMosaic, MismatchesAreNamed) {
  const BgrImage a = solid(64, 48, 1, 2, 3), small = solid(32, 48, 1, 2, 3);
  BgrImage out;
  EXPECT_THROW(labelled_mosaic({}, text_for(0), out), std::invalid_argument);
  EXPECT_THROW(labelled_mosaic({&a, nullptr}, text_for(2), out), std::invalid_argument);
  EXPECT_THROW(labelled_mosaic({&a, &a}, text_for(1), out), std::invalid_argument);
  try {
    labelled_mosaic({&a, &small}, text_for(2), out);
    FAIL() << "a smaller tile was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tile 1"), std::string::npos) << e.what();
  }
  BgrImage broken = a;
  broken.pixels.pop_back();
  EXPECT_THROW(labelled_mosaic({&broken}, text_for(1), out), std::invalid_argument);
}

TEST(DecorateOverview, AddsThePanelAndKeepsTheMapAwayFromTheText) {
  const BgrImage render = solid(400, 200, 90, 90, 90);
  OverviewText t;
  t.t = 12.5;
  t.E = 0.25;
  t.c_star = 0.7;
  t.metres_per_pixel = 0.05;
  t.robots = {{200.0, 100.0}};
  t.robot_labels = {"0"};
  BgrImage out;
  decorate_overview(render, t, out);
  EXPECT_EQ(out.width, 400 + overview_panel_width(200));
  EXPECT_EQ(out.height, 200);
  // Away from the corners' text and the robot's label, the map is untouched.
  const std::uint8_t* p = at(out, 300, 150);
  EXPECT_EQ(p[0], 90);
  EXPECT_EQ(p[1], 90);
  EXPECT_EQ(p[2], 90);
  // The colour bar runs from JET's dark blue (bottom) to dark red (top) on the panel.
  const int x = 400 + 12 + 4;
  int top = -1, bottom = -1;
  for (int y = 0; y < out.height; ++y) {
    const std::uint8_t* c = at(out, x, y);
    const bool coloured = c[0] != c[1] || c[1] != c[2];
    if (coloured && top < 0) top = y;
    if (coloured) bottom = y;
  }
  ASSERT_GT(bottom - top, 50);
  EXPECT_GT(at(out, x, top + 2)[2], 100);  // red at C*
  EXPECT_LT(at(out, x, top + 2)[0], 30);
  EXPECT_GT(at(out, x, bottom - 2)[0], 100);  // blue at 0
  EXPECT_LT(at(out, x, bottom - 2)[2], 30);
  // Something (the scale bar) is white in the bottom-left corner.
  bool white = false;
  for (int y = 180; y < 200; ++y)
    for (int xx = 10; xx < 60; ++xx)
      white |= at(out, xx, y)[0] == 255 && at(out, xx, y)[1] == 255 && at(out, xx, y)[2] == 255;
  EXPECT_TRUE(white);
}

TEST(DecorateOverview, NothingOnTheMapShowsThroughTheTimeAndELabel) {
  // The same map bare and crossed all over by white lines (footprint outlines), with a robot
  // whose id would fall on the label.
  const BgrImage bare = solid(400, 300, 90, 90, 90);
  BgrImage crossed = bare;
  for (int y = 0; y < crossed.height; ++y) {
    for (int x = 0; x < crossed.width; ++x) {
      if ((x + y) % 9 < 3 || y % 11 < 2) {
        std::uint8_t* p = crossed.pixels.data() + (static_cast<std::size_t>(y) * 400 + x) * 3;
        p[0] = p[1] = p[2] = 255;
      }
    }
  }
  OverviewText t;
  t.t = 12.5;
  t.E = 0.25;
  t.metres_per_pixel = 0.05;
  t.robots = {{40.0, 14.0}};
  t.robot_labels = {"3"};
  BgrImage a, b;
  decorate_overview(bare, t, a);
  decorate_overview(crossed, t, b);
  // The label's pixels: those of the top-left corner that decorating the bare map changed
  // (the id's too, where it falls off the label).
  int label = 0, same = 0, crossed_elsewhere = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 300; ++x) {
      const std::uint8_t* p = at(a, x, y);
      const bool changed = p[0] != 90 || p[1] != 90 || p[2] != 90;
      const std::uint8_t* q = at(b, x, y);
      const bool equal = p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
      if (changed) {
        ++label;
        same += equal;
      } else {
        crossed_elsewhere += !equal;
      }
    }
  }
  EXPECT_GT(label, 2000);  // a box, not only the glyphs
  EXPECT_EQ(same, label) << label - same << " of the label's pixels show the lines";
  EXPECT_GT(crossed_elsewhere, 1000);  // the lines are there around it
}

// The rows of the colour bar's ticks on the panel: the short lines right of the bar.
std::vector<int> overview_tick_rows(double c_star) {
  const BgrImage render = solid(400, 600, 90, 90, 90);
  OverviewText t;
  t.c_star = c_star;
  t.metres_per_pixel = 0.05;
  BgrImage out;
  decorate_overview(render, t, out);
  const int pw = overview_panel_width(600), bar_w = std::max(12, pw / 7);
  const int x = 400 + 10 + bar_w + 2;
  // Down to the bar's last coloured row: the key below has bright text too.
  int bar_bottom = 0;
  for (int y = 0; y < out.height; ++y) {
    const std::uint8_t* c = at(out, 400 + 10 + bar_w / 2, y);
    if (c[0] != c[1] || c[1] != c[2]) bar_bottom = y;
  }
  std::vector<int> rows;
  for (int y = 0; y <= bar_bottom + 1; ++y) {
    if (at(out, x, y)[0] > 200) rows.push_back(y);
  }
  return rows;
}

TEST(DecorateOverview, ColourBarIsTickedAtZeroTheNiceValuesAndCStar) {
  for (const auto& [c_star, inner] :
       {std::pair<double, std::vector<double>>{0.7, {0.2, 0.4, 0.6}},
        std::pair<double, std::vector<double>>{1.0, {0.2, 0.4, 0.6, 0.8}}}) {
    const std::vector<int> rows = overview_tick_rows(c_star);
    ASSERT_EQ(rows.size(), inner.size() + 2) << c_star << ": " << ::testing::PrintToString(rows);
    // Evenly spaced in value from 0 (the lowest row) to C* (the highest).
    const double bottom = rows.back(), top = rows.front();
    for (std::size_t k = 0; k < inner.size(); ++k) {
      const double want = bottom - (bottom - top) * inner[inner.size() - 1 - k] / c_star;
      EXPECT_NEAR(rows[k + 1], want, 1.0) << c_star << " tick " << k;
    }
  }
}

TEST(DecorateOverview, TheKeysFootprintIsAWhiteOutlineNotASwatch) {
  const BgrImage render = solid(400, 600, 90, 90, 90);
  OverviewText t;
  t.metres_per_pixel = 0.05;
  t.footprint_line_width = 6;
  BgrImage out;
  decorate_overview(render, t, out);
  // The white pixels of the panel below the colour bar: the footprint's sample alone (the
  // key's text and the swatch's edge are the panel's light grey).
  int x0 = out.width, x1 = -1, y0 = out.height, y1 = -1, white = 0;
  for (int y = out.height / 2; y < out.height; ++y) {
    for (int x = 400; x < out.width; ++x) {
      const std::uint8_t* p = at(out, x, y);
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) {
        ++white;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
  }
  ASSERT_GT(white, 20);
  EXPECT_GT(x1 - x0, 10);  // a sample of some size
  EXPECT_GT(y1 - y0, 5);
  // Inside the outline is the panel, not white.
  const std::uint8_t* inside = at(out, (x0 + x1) / 2, (y0 + y1) / 2);
  EXPECT_LT(inside[0], 100);
  EXPECT_LT(white, (x1 - x0 + 1) * (y1 - y0 + 1) * 2 / 3);
}

TEST(DecorateOverview, BadInputsAreErrors) {
  const BgrImage render = solid(100, 100, 1, 1, 1);
  OverviewText t;
  t.metres_per_pixel = 0.1;
  BgrImage out;
  EXPECT_NO_THROW(decorate_overview(render, t, out));
  t.metres_per_pixel = 0.0;
  EXPECT_THROW(decorate_overview(render, t, out), std::invalid_argument);
  t.metres_per_pixel = 0.1;
  t.robots = {{1.0, 1.0}};
  EXPECT_THROW(decorate_overview(render, t, out), std::invalid_argument);
  t.robots.clear();
  EXPECT_THROW(decorate_overview(BgrImage{}, t, out), std::invalid_argument);
}

TEST(CoveragePercent, AFewCellsLeftNeverReadAsNothingLeft) {
  EXPECT_EQ(coverage_percent(1.0), "100.0 %");
  EXPECT_EQ(coverage_percent(0.001), "0.1 %");
  // 8.7e-6 of D: "0.0 %" with one decimal, which a reader takes for E = 0.
  EXPECT_EQ(coverage_percent(8.7e-6), "0.00087 %");
  EXPECT_EQ(coverage_percent(0.0), "0 %");
}
