// The plots writer on its own: the gnuplot script it writes from the logs (series, columns,
// activations, paths), its warnings and errors, with a stand-in gnuplot on PATH that writes
// every `set output` file in each format; the real gnuplot's PNGs, SVGs and PDFs where it is
// installed; and no gnuplot.
#include "covsim/io/plots.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "covsim/io/heatmap.hpp"
#include "covsim/io/run_log.hpp"
#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::size_t count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = s.find(part); at != std::string::npos; at = s.find(part, at + 1)) ++n;
  return n;
}

std::string fmt(const char* f, double a, double b, double c, double d) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

// Answers --version; run as `gnuplot -e "fmt='svg'; outdir='<dir>/'" <script>` (the -e text
// is also shell), writes the format's name to each `set output` file of the script, prints
// $COVSIM_FAKE_GNUPLOT_SAY and exits with $COVSIM_FAKE_GNUPLOT_EXIT, or with 1 in the format
// $COVSIM_FAKE_GNUPLOT_FAIL_FMT; with COVSIM_FAKE_GNUPLOT_LAZY set it writes nothing.
const char* const kFakeGnuplot = R"sh(#!/bin/sh
if [ "$1" = "--version" ]; then echo "gnuplot 0.0 (covsim test stand-in)"; exit 0; fi
eval "$2"
if [ -z "$COVSIM_FAKE_GNUPLOT_LAZY" ]; then
  sed -n "s/^set output outdir\.'\(.*\)\.'\.fmt$/\1/p" "$3" | while read -r f; do
    printf '%s' "$fmt" > "$outdir$f.$fmt"
  done
fi
if [ -n "$COVSIM_FAKE_GNUPLOT_SAY" ]; then echo "$COVSIM_FAKE_GNUPLOT_SAY"; fi
if [ "$fmt" = "$COVSIM_FAKE_GNUPLOT_FAIL_FMT" ]; then echo "cannot draw $fmt"; exit 1; fi
exit "${COVSIM_FAKE_GNUPLOT_EXIT:-0}"
)sh";

class PlotsWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(root_ / "run");
    fs::create_directories(root_ / "bin");
    const char* path = std::getenv("PATH");
    saved_path_ = path != nullptr ? path : "";
    in_.dir = root_ / "run";
    in_.r = 1.5;
    in_.R_d = 4.0;
    in_.robots = 3;
    in_.scene_name = "plots_test";
  }
  void TearDown() override {
    ::setenv("PATH", saved_path_.c_str(), 1);
    for (const char* v : {"COVSIM_FAKE_GNUPLOT_SAY", "COVSIM_FAKE_GNUPLOT_EXIT",
                          "COVSIM_FAKE_GNUPLOT_LAZY", "COVSIM_FAKE_GNUPLOT_FAIL_FMT"}) {
      ::unsetenv(v);
    }
  }

  // The stand-in first on PATH; the shell's own tools after it.
  void use_fake_gnuplot() {
    const fs::path exe = root_ / "bin" / "gnuplot";
    write(exe, kFakeGnuplot);
    ::chmod(exe.c_str(), 0755);
    ::setenv("PATH", ((root_ / "bin").string() + ":/usr/bin:/bin").c_str(), 1);
  }

  // Robots k = 0, 1, 2 from (k, 2k) at 0.5 m/s along x and -0.25 along y for 10 s, rows every
  // 0.5 s; E falls from 1 to 0.5; one activation at 5 s logged for the team and per agent
  // (one line), another at 7.5 s, and an arrival that is not one.
  void write_logs(int robots = 3) {
    std::string ts = std::string(kTimeseriesHeader) + "\n", gl = std::string(kGlobalHeader) + "\n";
    for (int s = 0; s <= 20; ++s) {
      const double t = 0.5 * s;
      for (int k = 0; k < robots; ++k) {
        ts += fmt("%g,%g,%g,%g,0,0.5,0,coverage,1\n", t, k, k + 0.5 * t, 2.0 * k - 0.25 * t);
      }
      gl += fmt("%g,%g,%g,%g,0\n", t, 1.0 - 0.05 * t, 2.0 + 0.1 * t, 3.0 - 0.1 * t);
    }
    write(in_.dir / "timeseries.csv", ts);
    write(in_.dir / "global.csv", gl);
    write(in_.dir / "events.csv", std::string(kEventsHeader) + "\n" +
                                      "5,activated,-1,,,0\n"
                                      "5,sent,0,3,4,0\n"
                                      "5,sent,1,6,2,1\n"
                                      "6.25,arrived,0,3,4,0\n"
                                      "7.5,activated,-1,,,0\n");
  }

  std::string script() const { return read_file(in_.dir / "plots.gp"); }

  const TempDir temp_{"plots_writer_" + test_name()};
  const fs::path root_ = temp_.path();
  std::string saved_path_;
  PlotInputs in_;
};

TEST(PlotsColumns, AreTheLogsColumns) {
  // The script reads columns by number: E, the distances and a robot's x, y where the logs put
  // them.
  EXPECT_EQ(std::string(kGlobalHeader).rfind("t,E,min_pair_distance,min_obstacle_clearance,", 0),
            0u);
  EXPECT_EQ(std::string(kTimeseriesHeader).rfind("t,robot,x,y,", 0), 0u);
  EXPECT_EQ(std::string(kEventsHeader).rfind("t,kind,", 0), 0u);
}

TEST_F(PlotsWriter, ScriptHasEverySeriesFromTheLogs) {
  use_fake_gnuplot();
  write_logs();
  in_.obstacles = {Obstacle{{5.0, 6.0}, 1.25, 1.0}};
  in_.domain = Domain{0, -3, 10, 6};
  const auto warnings = write_plots(in_);
  for (const auto& w : warnings) ADD_FAILURE() << "unexpected warning: " << w;
  for (const char* f : {"plot_error.png", "plot_distances.png", "plot_paths.png", "plots.gp"}) {
    EXPECT_TRUE(fs::exists(in_.dir / f)) << f;
  }
  const std::string gp = script();
  // Fig. 10: E(t) over the logged time span, one dashed line per activation time.
  EXPECT_TRUE(has(gp, "set output outdir.'plot_error.'.fmt")) << gp;
  EXPECT_TRUE(has(gp, "plot 'global.csv' skip 1 using 1:2 with lines")) << gp;
  EXPECT_EQ(count(gp, "set xrange [0:10]"), 2u) << gp;
  EXPECT_EQ(count(gp, "set arrow from 5, graph 0 to 5, graph 1"), 1u) << gp;
  EXPECT_EQ(count(gp, "set arrow from 7.5, graph 0 to 7.5, graph 1"), 1u) << gp;
  EXPECT_EQ(count(gp, "set arrow from"), 2u) << "only activations: " << gp;
  EXPECT_TRUE(has(gp, "title 'supervisor activation'")) << gp;
  // Fig. 11A: both distances and the two radii.
  EXPECT_TRUE(has(gp, "set output outdir.'plot_distances.'.fmt")) << gp;
  EXPECT_TRUE(has(gp,
                  "'global.csv' skip 1 using 1:3 with lines lw 2 lc rgb '#1f77b4' title 'min "
                  "inter-agent distance'"))
      << gp;
  EXPECT_TRUE(has(gp,
                  "'global.csv' skip 1 using 1:4 with lines lw 2 lc rgb '#ff7f0e' title 'min "
                  "agent-obstacle clearance'"))
      << gp;
  EXPECT_TRUE(has(gp, "1.5 with lines lw 2 dt 2 lc rgb 'red' title 'avoidance radius r = 1.5 m'"))
      << gp;
  EXPECT_TRUE(has(gp, "4 with lines lw 2 dt 2 lc rgb '#00a000' title 'detection radius R_d = 4 m'"))
      << gp;
  // Fig. 11B: a path per robot in its colour, its first and last points, D and the obstacle.
  EXPECT_TRUE(has(gp, "set output outdir.'plot_paths.'.fmt")) << gp;
  for (int k = 0; k < 3; ++k) {
    const std::string n = std::to_string(k);
    EXPECT_TRUE(has(gp, "'timeseries.csv' skip 1 using ($2==" + n +
                            " ? $3 : NaN):4 with lines lt " + std::to_string(k + 1) +
                            " title 'robot " + n + "'"))
        << gp;
  }
  EXPECT_TRUE(has(gp, "$ends << EOD\n0,0,5,-2.5,1\n1,2,6,-0.5,2\n2,4,7,1.5,3\nEOD\n")) << gp;
  EXPECT_TRUE(has(gp, "set object 1 rect from 0,-3 to 10,6 behind")) << gp;
  EXPECT_TRUE(has(gp, "set object 2 circle at 5,6 size 1.25 front")) << gp;
  EXPECT_TRUE(has(gp, "title 'domain D'")) << gp;
  // The view holds D and every path, 3 % of the larger side around them.
  EXPECT_TRUE(has(gp, "set xrange [-0.3:10.3]\nset yrange [-3.3:6.3]\n")) << gp;
  EXPECT_TRUE(has(gp, "set title 'Robot paths (plots_test)' noenhanced")) << gp;
}

TEST_F(PlotsWriter, TeamSizeComesFromTheLogsWhenNotGiven) {
  use_fake_gnuplot();
  write_logs(4);
  in_.robots = 0;
  write_plots(in_);
  const std::string gp = script();
  EXPECT_TRUE(has(gp, "($2==3 ? $3 : NaN):4")) << gp;
  EXPECT_FALSE(has(gp, "($2==4 ? $3 : NaN):4")) << gp;
}

TEST_F(PlotsWriter, OneRobotWithoutObstaclesPlotsOnlyTheRadii) {
  use_fake_gnuplot();
  write_logs(1);
  in_.robots = 1;
  const auto warnings = write_plots(in_);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "one robot and no obstacles: the distance plot shows only r and R_d");
  const std::string gp = script();
  EXPECT_FALSE(has(gp, "using 1:3")) << gp;
  EXPECT_FALSE(has(gp, "using 1:4")) << gp;
  EXPECT_TRUE(has(gp, "title 'avoidance radius r = 1.5 m'")) << gp;
  EXPECT_FALSE(has(gp, "domain D")) << "no domain given: " << gp;
}

TEST_F(PlotsWriter, MissingLogsAreWarningsAndSkipTheirPlots) {
  use_fake_gnuplot();
  write_logs();
  fs::remove(in_.dir / "global.csv");
  fs::remove(in_.dir / "events.csv");
  const auto warnings = write_plots(in_);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], "cannot read " + (in_.dir / "global.csv").string() +
                             ": error and distance plots skipped");
  EXPECT_EQ(warnings[1], "cannot read " + (in_.dir / "events.csv").string() +
                             ": no supervisor activations drawn");
  const std::string gp = script();
  EXPECT_FALSE(has(gp, "'plot_error.'")) << gp;
  EXPECT_FALSE(has(gp, "'plot_distances.'")) << gp;
  EXPECT_TRUE(has(gp, "'plot_paths.'")) << gp;
  EXPECT_TRUE(fs::exists(in_.dir / "plot_paths.png"));
  EXPECT_FALSE(fs::exists(in_.dir / "plot_error.png"));
}

TEST_F(PlotsWriter, LogsWithoutRowsWriteNothing) {
  use_fake_gnuplot();
  write(in_.dir / "timeseries.csv", std::string(kTimeseriesHeader) + "\n");
  write(in_.dir / "global.csv", std::string(kGlobalHeader) + "\n");
  write(in_.dir / "events.csv", std::string(kEventsHeader) + "\n");
  const auto warnings = write_plots(in_);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0],
            (in_.dir / "global.csv").string() + " has no rows: error and distance plots skipped");
  EXPECT_EQ(warnings[1],
            (in_.dir / "timeseries.csv").string() + " has no rows: paths plot skipped");
  EXPECT_EQ(std::distance(fs::directory_iterator(in_.dir), fs::directory_iterator()), 3)
      << "only the logs";
}

TEST_F(PlotsWriter, SceneNameIsQuotedForGnuplot) {
  use_fake_gnuplot();
  write_logs();
  in_.scene_name = "it's\nhere";
  write_plots(in_);
  const std::string gp = script();
  EXPECT_TRUE(has(gp, "# covsim plots of scene it's here.\n")) << gp;
  EXPECT_TRUE(has(gp, "set title 'Global coverage error E(t) (it''s here)' noenhanced")) << gp;
}

TEST_F(PlotsWriter, GnuplotOutputBecomesWarnings) {
  use_fake_gnuplot();
  write_logs();
  ::setenv("COVSIM_FAKE_GNUPLOT_SAY", "warning: something odd", 1);
  const auto warnings = write_plots(in_);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "gnuplot: warning: something odd");
}

TEST_F(PlotsWriter, GnuplotFailingThrowsNamingTheScriptWithItsOutput) {
  use_fake_gnuplot();
  write_logs();
  ::setenv("COVSIM_FAKE_GNUPLOT_SAY", "line 7: undefined variable", 1);
  ::setenv("COVSIM_FAKE_GNUPLOT_EXIT", "1", 1);
  try {
    write_plots(in_);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_TRUE(has(m, (in_.dir / "plots.gp").string())) << m;
    EXPECT_TRUE(has(m, "line 7: undefined variable")) << m;
  }
  EXPECT_TRUE(fs::exists(in_.dir / "plots.gp")) << "the script stays, to be fixed and re-run";
}

TEST_F(PlotsWriter, APlotGnuplotDidNotWriteIsAnError) {
  use_fake_gnuplot();
  write_logs();
  ::setenv("COVSIM_FAKE_GNUPLOT_LAZY", "1", 1);
  try {
    write_plots(in_);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(has(e.what(), "did not write '" + (in_.dir / "plot_error.png").string() + "'"))
        << e.what();
  }
}

TEST_F(PlotsWriter, WithoutGnuplotReturnsTheWarningAndWritesNothing) {
  write_logs();
  ::setenv("PATH", "/nonexistent-covsim", 1);
  EXPECT_FALSE(gnuplot_available());
  const auto warnings = write_plots(in_);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "gnuplot not found: plots skipped (install gnuplot-nox)");
  EXPECT_EQ(std::distance(fs::directory_iterator(in_.dir), fs::directory_iterator()), 3)
      << "only the logs";
}

TEST_F(PlotsWriter, RealGnuplotWritesThePngs) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  write_logs();
  in_.obstacles = {Obstacle{{5.0, 6.0}, 1.25, 1.0}};
  in_.domain = Domain{0, -3, 10, 6};
  const auto warnings = write_plots(in_);
  for (const auto& w : warnings) ADD_FAILURE() << "unexpected warning: " << w;
  for (const char* f : {"plot_error.png", "plot_distances.png", "plot_paths.png"}) {
    const BgrImage img = read_image_bgr(in_.dir / f);  // a PNG, at the script's terminal size
    EXPECT_EQ(img.width, 1000) << f;
    EXPECT_EQ(img.height, 700) << f;
  }
}

TEST(PlotFormatsExtensions, PngComesFirst) {
  EXPECT_EQ(plot_extensions(PlotFormats::png), (std::vector<std::string>{"png"}));
  EXPECT_EQ(plot_extensions(PlotFormats::png_svg), (std::vector<std::string>{"png", "svg"}));
  EXPECT_EQ(plot_extensions(PlotFormats::png_pdf), (std::vector<std::string>{"png", "pdf"}));
  EXPECT_EQ(plot_extensions(PlotFormats::png_svg_pdf),
            (std::vector<std::string>{"png", "svg", "pdf"}));
  EXPECT_EQ(PlotInputs{}.formats, plot_extensions(PlotFormats::png_svg)) << "the scene's default";
}

TEST_F(PlotsWriter, EachFormatIsDrawnBesideThePngs) {
  use_fake_gnuplot();
  write_logs();
  in_.formats = plot_extensions(PlotFormats::png_svg_pdf);
  const auto warnings = write_plots(in_);
  for (const auto& w : warnings) ADD_FAILURE() << "unexpected warning: " << w;
  for (const char* stem : {"plot_error", "plot_distances", "plot_paths"}) {
    for (const char* ext : {"png", "svg", "pdf"}) {
      const fs::path f = in_.dir / (std::string(stem) + "." + ext);
      EXPECT_EQ(read_file(f), ext) << f << ": drawn by the run in its own format";
    }
  }
  // The logs, the script and nine plots: the temporary folder is gone.
  EXPECT_EQ(std::distance(fs::directory_iterator(in_.dir), fs::directory_iterator()), 13);
  const std::string gp = script();
  EXPECT_TRUE(has(gp, "if (fmt eq 'svg') set terminal svg size 1000,700")) << gp;
  EXPECT_TRUE(has(gp, "if (fmt eq 'pdf') set terminal pdfcairo size 10in,7in")) << gp;
  EXPECT_TRUE(has(gp, "if (!exists('fmt')) fmt = 'png'\n")) << gp;
}

TEST_F(PlotsWriter, AFormatFailingLeavesNoPlotAtAll) {
  use_fake_gnuplot();
  write_logs();
  in_.formats = plot_extensions(PlotFormats::png_svg_pdf);
  ::setenv("COVSIM_FAKE_GNUPLOT_FAIL_FMT", "pdf", 1);
  try {
    write_plots(in_);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(has(e.what(), "gnuplot failed on '" + (in_.dir / "plots.gp").string() + "' (pdf)"))
        << e.what();
    EXPECT_TRUE(has(e.what(), "cannot draw pdf")) << e.what();
  }
  // The PNGs and SVGs that were drawn before the PDF failed never reached the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(in_.dir), fs::directory_iterator()), 4)
      << "the logs and the script";
}

TEST_F(PlotsWriter, RealGnuplotWritesSvgAndPdf) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  write_logs();
  in_.domain = Domain{0, -3, 10, 6};
  in_.formats = plot_extensions(PlotFormats::png_svg_pdf);
  const auto warnings = write_plots(in_);
  for (const auto& w : warnings) ADD_FAILURE() << "unexpected warning: " << w;
  for (const char* stem : {"plot_error", "plot_distances", "plot_paths"}) {
    const std::string svg = read_file(in_.dir / (std::string(stem) + ".svg"));
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << stem;
    EXPECT_TRUE(has(svg, "<svg")) << stem;
    EXPECT_TRUE(has(svg, "viewBox=\"0 0 1000 700\"")) << stem;
    EXPECT_TRUE(has(svg, "</svg>")) << stem << ": complete";
    const std::string pdf = read_file(in_.dir / (std::string(stem) + ".pdf"));
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u) << stem;
    EXPECT_TRUE(has(pdf, "%%EOF")) << stem << ": complete";
  }
  EXPECT_TRUE(has(read_file(in_.dir / "plot_paths.svg"), "robot 2")) << "the key's text is text";
}

}  // namespace
}  // namespace covsim
