#include "covsim/io/run_log.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <system_error>

#include "covsim/io/plots.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;
using namespace covsim;

namespace {

double from_bits(std::uint64_t b) {
  double v = 0.0;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

std::uint64_t bits_of(double v) {
  std::uint64_t b = 0;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(RunLog, FormatsDoublesAsTheShortestRoundTrip) {
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(format_double(12345678901.0), "12345678901");
  EXPECT_EQ(format_double(1e22), "1e+22");
  EXPECT_EQ(format_double(1e-300), "1e-300");
  EXPECT_EQ(format_double(-2.5), "-2.5");
  EXPECT_EQ(format_double(0.0), "0");
  EXPECT_EQ(format_double(-0.0), "-0");
  EXPECT_EQ(format_double(1.0), "1");
  EXPECT_EQ(format_double(180.0), "180");
  EXPECT_EQ(format_double(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_double(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_double(std::nan("")), "nan");
}

// Every double reads back to itself, bit for bit: random bit patterns (which cover
// subnormals, huge values and both signs), the edges of the range and negative zero.
TEST(RunLog, FormattedDoublesRoundTrip) {
  auto round_trips = [](double v) {
    const std::string s = format_double(v);
    double back = 0.0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), back);
    EXPECT_EQ(r.ec, std::errc{}) << s;
    EXPECT_EQ(r.ptr, s.data() + s.size()) << s;
    EXPECT_EQ(bits_of(back), bits_of(v)) << s;
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;  // what a reader of the CSV does
    EXPECT_EQ(s.find(','), std::string::npos) << s;      // never a locale's decimal comma
  };
  using L = std::numeric_limits<double>;
  for (double v : {0.0, -0.0, L::min(), -L::min(), L::denorm_min(), -L::denorm_min(), L::max(),
                   L::lowest(), L::epsilon(), 1.0 + L::epsilon(), 0.1 + 0.2, 1e23, 5e-324,
                   2.2250738585072009e-308, 9007199254740993.0, 1.0 / 3.0, 2.0 / 3.0}) {
    round_trips(v);
  }
  std::mt19937_64 rng(20240607);
  for (int k = 0; k < 200000; ++k) {
    const double v = from_bits(rng());
    if (!std::isfinite(v)) continue;
    round_trips(v);
  }
  // Subnormals in particular, and values of the size a run logs.
  std::uniform_int_distribution<std::uint64_t> mantissa(1, (std::uint64_t{1} << 52) - 1);
  std::uniform_real_distribution<double> moderate(-1e4, 1e4);
  for (int k = 0; k < 20000; ++k) {
    round_trips(from_bits(mantissa(rng)));
    round_trips(-from_bits(mantissa(rng)));
    round_trips(moderate(rng));
  }
}

TEST(RunLog, RobotRow) {
  const RobotRow r{12.5, 3,    Pose{1.25, -2.0, 3.14159265358979}, 0.75, -0.1, "to_waypoint", 42.0,
                   0.9,  -0.2, "obstacle_bound+drive_limit"};
  EXPECT_EQ(format_robot_row(r),
            "12.5,3,1.25,-2,3.14159265358979,0.75,-0.1,to_waypoint,42,0.9,-0.2,"
            "obstacle_bound+drive_limit");
  EXPECT_EQ(std::string(kTimeseriesHeader),
            "t,robot,x,y,theta,u,omega,mode,e,law_u,law_omega,cuts");
  EXPECT_EQ(format_final_robot_row(20.0, 1, Pose{1.0, 2.0, 0.5}, 3.0), "20,1,1,2,0.5,,,end,3,,,");
}

// A log's time is a whole number of steps: 510 steps of 0.01 s read 5.1, not the double's
// shortest text 5.1000000000000005; round(t / dt) gives the step back.
TEST(RunLog, TimesReadAsPeopleWriteThem) {
  EXPECT_EQ(format_time(510 * 0.01), "5.1");
  EXPECT_EQ(format_time(7 * 0.1), "0.7");
  EXPECT_EQ(format_time(0.0), "0");
  EXPECT_EQ(format_time(-0.0), "0");
  EXPECT_EQ(format_time(600.0), "600");
  EXPECT_EQ(format_time(1.0e-9), "0.000000001");
  EXPECT_EQ(format_time(std::numeric_limits<double>::infinity()), "inf");
  for (long steps : {1L, 7L, 510L, 123457L, 10000000L}) {
    const double t = static_cast<double>(steps) * 0.01;
    EXPECT_EQ(std::lround(std::stod(format_time(t)) / 0.01), steps);
  }
}

TEST(RunLog, GlobalRow) {
  const GlobalRow r{0.1, 0.987654321012, 3.5, std::numeric_limits<double>::infinity(), 2};
  EXPECT_EQ(format_global_row(r), "0.1,0.987654321012,3.5,inf,2");
  EXPECT_EQ(std::string(kGlobalHeader), "t,E,min_pair_distance,min_obstacle_clearance,contacts");
}

TEST(RunLog, EventRow) {
  SupervisorEvent e;
  e.t = 180.0;
  e.kind = SupervisorEvent::Kind::activated;
  e.agent = -1;
  EXPECT_EQ(format_event_row(e), "180,activated,-1,0,0,0");
  e.kind = SupervisorEvent::Kind::gave_up;
  e.agent = 2;
  e.waypoint = {10.5, -3.25};
  e.random_pick = true;
  EXPECT_EQ(format_event_row(e), "180,gave_up,2,10.5,-3.25,1");
  e.kind = SupervisorEvent::Kind::arrived;
  EXPECT_EQ(format_event_row(e).substr(0, 12), "180,arrived,");
  e.kind = SupervisorEvent::Kind::resumed;
  EXPECT_EQ(format_event_row(e).substr(0, 12), "180,resumed,");
  e.kind = SupervisorEvent::Kind::sent;
  EXPECT_EQ(format_event_row(e).substr(0, 9), "180,sent,");
  e.kind = SupervisorEvent::Kind::sent_alone;
  EXPECT_EQ(format_event_row(e).substr(0, 15), "180,sent_alone,");
  EXPECT_EQ(std::string(kEventsHeader), "t,kind,robot,x,y,random");
}

TEST(RunLog, CsvLogWritesHeaderAndRowsDeterministically) {
  const TempDir temp("run_log");
  const fs::path& dir = temp.path();
  auto write = [&](const fs::path& f) {
    CsvLog log(f, kGlobalHeader);
    for (int k = 0; k < 3; ++k) log.row(format_global_row({0.1 * k, 1.0 / (k + 1), 2.0, 3.0, k}));
    log.close();
    log.close();  // a second close is a no-op
  };
  write(dir / "a.csv");
  write(dir / "b.csv");
  const std::string a = read_file(dir / "a.csv");
  EXPECT_EQ(a,
            "t,E,min_pair_distance,min_obstacle_clearance,contacts\n"
            "0,1,2,3,0\n"
            "0.1,0.5,2,3,1\n"
            "0.2,0.3333333333333333,2,3,2\n");
  EXPECT_EQ(a, read_file(dir / "b.csv"));
}

TEST(RunLog, CsvLogThrowsNamingTheFile) {
  const fs::path missing = fs::temp_directory_path() / "covsim_no_such_dir" / "x" / "global.csv";
  try {
    CsvLog log(missing, kGlobalHeader);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
}

TEST(RunLog, CsvLogReportsAFullDisk) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  CsvLog log("/dev/full", kGlobalHeader);
  try {
    for (int k = 0; k < 100000; ++k) log.row(format_global_row({0.1 * k, 0.5, 2.0, 3.0, k}));
    log.close();
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/dev/full"), std::string::npos) << msg;
    EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
  }
}

TEST(RunLog, RowAfterCloseThrows) {
  const fs::path f =
      fs::temp_directory_path() / ("covsim_closed_" + std::to_string(::getpid()) + ".csv");
  CsvLog log(f, "a");
  log.close();
  EXPECT_THROW(log.row("1"), std::runtime_error);
  fs::remove(f);
}

TEST(Json, EmptyObject) {
  EXPECT_EQ(JsonObject().dump(), "{}");
  EXPECT_EQ(JsonObject().dump(0), "{}");
}

TEST(Json, ScalarsInInsertionOrder) {
  JsonObject o;
  o.add("zeta", 1.5).add("alpha", 3).add("big", std::int64_t{9007199254740993}).add("ok", true);
  o.add("no", false).add("name", "panagou").add_null("none").add("count", std::size_t{7});
  EXPECT_EQ(o.dump(),
            "{\n"
            "  \"zeta\": 1.5,\n"
            "  \"alpha\": 3,\n"
            "  \"big\": 9007199254740993,\n"
            "  \"ok\": true,\n"
            "  \"no\": false,\n"
            "  \"name\": \"panagou\",\n"
            "  \"none\": null,\n"
            "  \"count\": 7\n"
            "}");
  EXPECT_EQ(o.dump(0),
            "{\"zeta\":1.5,\"alpha\":3,\"big\":9007199254740993,\"ok\":true,\"no\":false,"
            "\"name\":\"panagou\",\"none\":null,\"count\":7}");
}

TEST(Json, NonFiniteIsNull) {
  JsonObject o;
  o.add("a", std::nan("")).add("b", std::numeric_limits<double>::infinity()).add("c", -HUGE_VAL);
  EXPECT_EQ(o.dump(0), "{\"a\":null,\"b\":null,\"c\":null}");
}

// nlohmann-json writes the shortest text that reads back, a whole double with its ".0".
TEST(Json, DoublesRoundTripShortest) {
  JsonObject o;
  o.add("a", 0.1).add("b", 1.0 / 3.0).add("c", 1e-300).add("d", 2.0).add("e", -0.0);
  EXPECT_EQ(o.dump(0), "{\"a\":0.1,\"b\":0.3333333333333333,\"c\":1e-300,\"d\":2.0,\"e\":-0.0}");
}

// A string that is not UTF-8 (a file name from another encoding) is written with U+FFFD,
// never as bytes that make the file unreadable JSON.
TEST(Json, InvalidUtf8IsReplaced) {
  JsonObject o;
  o.add("path", std::string("run\xff\xfe.yaml"));
  EXPECT_EQ(o.dump(0), "{\"path\":\"run\xef\xbf\xbd\xef\xbf\xbd.yaml\"}");
}

TEST(Json, EscapesStrings) {
  JsonObject o;
  o.add("k\"ey", std::string("q\"b\\s/n\nt\tc\x01 \xc3\xa9"));
  EXPECT_EQ(o.dump(0), "{\"k\\\"ey\":\"q\\\"b\\\\s/n\\nt\\tc\\u0001 \xc3\xa9\"}");
  EXPECT_EQ(json_quote("\b\f\r"), "\"\\b\\f\\r\"");
}

TEST(Json, NestingAndArrays) {
  JsonObject inner;
  inner.add("x", 1).add("y", 2.5);
  JsonObject robot;
  robot.add("id", 0);
  JsonObject o;
  o.add("scene", "s").add("inner", inner).add("empty", JsonObject());
  o.add("times", std::vector<double>{1.0, 2.5, std::nan("")});
  o.add("names", std::vector<std::string>{"a", "b\"c"});
  o.add("robots", std::vector<JsonObject>{robot, robot});
  o.add("none", std::vector<double>{});
  EXPECT_EQ(o.dump(),
            "{\n"
            "  \"scene\": \"s\",\n"
            "  \"inner\": {\n"
            "    \"x\": 1,\n"
            "    \"y\": 2.5\n"
            "  },\n"
            "  \"empty\": {},\n"
            "  \"times\": [\n"
            "    1.0,\n"
            "    2.5,\n"
            "    null\n"
            "  ],\n"
            "  \"names\": [\n"
            "    \"a\",\n"
            "    \"b\\\"c\"\n"
            "  ],\n"
            "  \"robots\": [\n"
            "    {\n"
            "      \"id\": 0\n"
            "    },\n"
            "    {\n"
            "      \"id\": 0\n"
            "    }\n"
            "  ],\n"
            "  \"none\": []\n"
            "}");
  EXPECT_EQ(o.dump(0),
            "{\"scene\":\"s\",\"inner\":{\"x\":1,\"y\":2.5},\"empty\":{},\"times\":[1.0,2.5,null],"
            "\"names\":[\"a\",\"b\\\"c\"],\"robots\":[{\"id\":0},{\"id\":0}],\"none\":[]}");
}

TEST(Json, AddingAKeyAgainReplacesItInPlace) {
  JsonObject o;
  o.add("a", 1).add("b", 2).add("a", "again");
  EXPECT_EQ(o.dump(0), "{\"a\":\"again\",\"b\":2}");
  EXPECT_EQ(o.size(), 2u);
  o.add("self", o);
  EXPECT_EQ(o.dump(0), "{\"a\":\"again\",\"b\":2,\"self\":{\"a\":\"again\",\"b\":2}}");
}

TEST(Json, Deterministic) {
  auto build = [] {
    JsonObject o;
    o.add("E_final", 0.123456789).add("real_time_factor", 123.4).add("seed", 42);
    return o.dump();
  };
  EXPECT_EQ(build(), build());
}

// The logs as the runner writes them, drawn by gnuplot (skipped where gnuplot is missing).
class PlotsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    CsvLog ts(dir_ / "timeseries.csv", kTimeseriesHeader);
    CsvLog gl(dir_ / "global.csv", kGlobalHeader);
    CsvLog ev(dir_ / "events.csv", kEventsHeader);
    for (int s = 0; s <= 100; ++s) {
      const double t = 0.1 * s;
      for (int k = 0; k < 3; ++k) {
        ts.row(format_robot_row(
            {t, k, Pose{k + 0.1 * t, std::sin(t), 0.0}, 1.0, 0.0, "coverage", 1.0, 1.0, 0.0, ""}));
      }
      gl.row(format_global_row({t, 1.0 - 0.05 * t, 2.0 + std::cos(t), 1.5, 0}));
    }
    SupervisorEvent e;
    e.t = 5.0;
    ev.row(format_event_row(e));
    ts.close();
    gl.close();
    ev.close();
    in_.dir = dir_;
    in_.r = 1.0;
    in_.R_d = 3.0;
    in_.robots = 3;
    in_.scene_name = "unit_test";
    in_.obstacles = {Obstacle{{5.0, 5.0}, 1.0, 1.0}};
  }
  const TempDir temp_{"plots_" + test_name()};
  const fs::path dir_ = temp_.path();
  PlotInputs in_;
};

TEST_F(PlotsTest, WritesThreePlotsAndTheScript) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  const auto warnings = write_plots(in_);
  for (const auto& w : warnings) ADD_FAILURE() << "unexpected warning: " << w;
  for (const char* f : {"plot_error.png", "plot_distances.png", "plot_paths.png", "plots.gp"}) {
    EXPECT_GT(fs::file_size(dir_ / f), 0u) << f;
  }
  const std::string gp = read_file(dir_ / "plots.gp");
  EXPECT_NE(gp.find("set arrow from 5, graph 0"), std::string::npos);  // the activation
}

TEST_F(PlotsTest, WithoutGnuplotWarnsAndWritesNothing) {
  const char* path = std::getenv("PATH");
  const std::string saved = path != nullptr ? path : "";
  ::setenv("PATH", "/nonexistent-covsim", 1);
  const auto warnings = write_plots(in_);
  ::setenv("PATH", saved.c_str(), 1);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "gnuplot not found: plots skipped (install gnuplot-nox)");
  EXPECT_FALSE(fs::exists(dir_ / "plots.gp"));
  EXPECT_FALSE(fs::exists(dir_ / "plot_error.png"));
}

}  // namespace
