#include "covsim/app/cli.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "support/files.hpp"

namespace covsim {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

Result run(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = cli_main(args, out, err);
  return {code, out.str(), err.str()};
}

const std::string kSmall = std::string(COVSIM_TEST_DIR) + "/scenes/small.yaml";

// Everything in `dir`, recursively, with contents: to show that nothing was touched.
std::string snapshot(const fs::path& dir) {
  std::string out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    out += e.path().string() + "\n";
    if (e.is_regular_file()) out += read_file(e.path()) + "\n";
  }
  return out;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Cli, HelpAndUsageErrors) {
  const Result help = run({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_TRUE(has(help.out, "usage: covsim COMMAND [options]")) << help.out;
  for (const char* command :
       {"run", "sweep", "report", "clean", "defaults", "reference", "summary-reference"})
    EXPECT_TRUE(has(help.out, std::string("\n  ") + command + " ")) << command << help.out;
  const Result none = run({});
  EXPECT_EQ(none.code, 2);
  EXPECT_TRUE(has(none.err, "usage: covsim COMMAND")) << none.err;
  const Result bad = run({"run", kSmall, "--bogus"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(has(bad.err, "unknown option '--bogus'")) << bad.err;
  EXPECT_EQ(run({"run"}).code, 2);
  EXPECT_EQ(run({"run", kSmall, "--threads", "0"}).code, 2);
  const Result fly = run({"fly"});
  EXPECT_EQ(fly.code, 2);
  EXPECT_TRUE(has(fly.err, "unknown command 'fly'\n")) << "nothing is close to it: " << fly.err;
  const Result version = run({"--version"});
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.out.rfind("covsim ", 0), 0u) << version.out;
}

// Every command's help: exit 0 on stdout, nothing on stderr, and what the hand-written
// texts said: each option, the defaults, the exit statuses.
TEST(Cli, EveryCommandHasItsHelp) {
  const std::map<std::string, std::vector<std::string>> says = {
      {"run",
       {"usage: covsim run SCENE [options]",
        "--out DIR",
        "--overwrite",
        "--skip-complete",
        "--set KEY=VALUE",
        "--duration T",
        "--seed N",
        "--threads N",
        "1 to 256",
        "--no-render",
        "--device N",
        "0 to 1024",
        "COVSIM_EGL_DEVICE",
        "--max-memory SIZE",
        "COVSIM_MAX_MEMORY",
        "half of physical memory",
        "--quiet",
        "-h, --help",
        "SIGINT (Ctrl-C) or SIGTERM",
        "exit status: 0 done, 1 run failed",
        "2 bad input",
        "130 / 143"}},
      {"sweep",
       {"usage: covsim sweep SWEEP [options]", "--jobs N", "1 to 1024", "--emit ENGINE FILE",
        "parallel --jobs N < FILE", "sbatch FILE", "--out DIR", "--threads N", "--rerun",
        "--overwrite", "--dry-run", "--quiet", "exit status: 0 every run complete", "130 / 143"}},
      {"report",
       {"usage: covsim report DIR... [options]", "--out DIR", "--quiet", "exit status: 0 done"}},
      {"clean",
       {"usage: covsim clean [DIR...] [options]", "--incomplete", "--dry-run", "/tmp itself",
        "exit status: 0 done"}},
      {"defaults", {"usage: covsim defaults [options]", "exit status: 0 done"}},
      {"reference", {"usage: covsim reference [options]", "exit status: 0 done"}},
      {"summary-reference", {"usage: covsim summary-reference [options]", "exit status: 0 done"}}};
  for (const auto& [command, parts] : says) {
    for (const char* flag : {"--help", "-h"}) {
      const Result r = run({command, flag});
      EXPECT_EQ(r.code, 0) << command << " " << flag;
      EXPECT_EQ(r.err, "") << command;
      for (const std::string& part : parts) EXPECT_TRUE(has(r.out, part)) << part << "\n" << r.out;
    }
  }
}

TEST(Cli, AMistypedCommandIsSuggestedWithCovsimsOwnHelp) {
  const Result r = run({"rn", "x.yaml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "covsim: unknown command 'rn': did you mean 'run'?\n"
            "covsim: see 'covsim --help'\n");
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(has(run({"swep", "s.yaml"}).err, "did you mean 'sweep'?"));
  EXPECT_TRUE(has(run({"--quite"}).err, "unknown option '--quite'")) << run({"--quite"}).err;
}

TEST(Cli, AMistypedOptionIsSuggestedWithTheCommandsHelp) {
  const Result r = run({"run", kSmall, "--duratoin", "5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "covsim run: unknown option '--duratoin': did you mean '--duration'?\n"
            "covsim run: see 'covsim run --help'\n");
  EXPECT_TRUE(has(run({"run", kSmall, "--dur=5"}).err, "'--dur': did you mean '--duration'?"));
  const Result c = run({"clean", "--incomplet"});
  EXPECT_TRUE(has(c.err, "unknown option '--incomplet': did you mean '--incomplete'?")) << c.err;
  EXPECT_TRUE(has(c.err, "see 'covsim clean --help'")) << c.err;
  const Result s = run({"sweep", "s.yaml", "--dryrun"});
  EXPECT_TRUE(has(s.err, "did you mean '--dry-run'?")) << s.err;
  EXPECT_TRUE(has(s.err, "see 'covsim sweep --help'")) << s.err;
}

// Every hostile command line exits 2, names what is wrong with its value, points to the
// right command's help, and touches nothing.
TEST(Cli, BadCommandLinesAreNamedAndTouchNothing) {
  const fs::path base = fresh_temp_dir("cli_test_hostile");
  fs::create_directories(base);
  const std::string out = (base / "run").string();
  std::ofstream(base / "sweep.yaml") << "base: " << kSmall << "\naxes:\n  seed: [1, 2]\n";
  const std::string sweep = (base / "sweep.yaml").string();
  const std::string sweep_out = (base / "sweep").string();
  const std::string before = snapshot(base);
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"run", kSmall, "--out", out, "--threads"}, "option --threads needs a value"},
      {{"run", kSmall, "--out"}, "option --out needs a value"},
      {{"run", kSmall, "--out", out, "--threads", "0"},
       "option --threads: '0' is not an integer in [1, 256]"},
      {{"run", kSmall, "--out", out, "--threads=257"}, "'257' is not an integer in [1, 256]"},
      {{"run", kSmall, "--out", out, "--threads", "2x"}, "'2x' is not an integer"},
      {{"run", kSmall, "--out", out, "--device", "1025"},
       "option --device: '1025' is not an integer in [0, 1024]"},
      {{"run", kSmall, "--out", out, "--device", "-1"}, "'-1' is not an integer in [0, 1024]"},
      {{"run", kSmall, "--out", out, "--bogus"}, "unknown option '--bogus'"},
      {{"run", kSmall, "--out", out, "--quiet=yes"}, "option --quiet takes no value"},
      {{"run", kSmall, kSmall, "--out", out},
       "more than one SCENE given ('" + kSmall + "' and '" + kSmall + "')"},
      {{"run", "--out", out}, "no SCENE given"},
      {{"run", kSmall, "--out", out, "--max-memory", "lots"},
       "option --max-memory: 'lots' is not a size"},
      {{"sweep", sweep, "--out", sweep_out, "--jobs", "0"},
       "option --jobs: '0' is not an integer in [1, 1024]"},
      {{"sweep", sweep, "--out", sweep_out, "--emit", "parallel"},
       "option --emit needs 2 values (--emit ENGINE FILE)"},
      {{"sweep", sweep, "--out", sweep_out, "--emit", "make", out},
       "option --emit: 'make' is not an engine (parallel or slurm)"},
      {{"sweep", sweep, sweep, "--out", sweep_out}, "more than one SWEEP given"},
      {{"sweep", "--out", sweep_out}, "no SWEEP given"},
      {{"report", "--out", out}, "no DIR given"},
      {{"report", base.string(), "--out", out, "--bogus"}, "unknown option '--bogus'"},
      {{"clean", base.string(), "--dry-run=1"}, "option --dry-run takes no value"},
      {{"defaults", "extra"}, "'covsim defaults' takes no arguments (got 'extra')"},
      {{"reference", "--bogus"}, "unknown option '--bogus'"},
  };
  for (const Case& c : cases) {
    const Result r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args.back() << "\n" << r.err;
    EXPECT_TRUE(has(r.err, c.says)) << c.says << " in\n" << r.err;
    EXPECT_TRUE(has(r.err, "see 'covsim " + c.args.front() + " --help'")) << r.err;
    EXPECT_EQ(r.out, "") << r.out;
  }
  EXPECT_EQ(snapshot(base), before);
  fs::remove_all(base);
}

// Sets an environment variable for its scope, restoring what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// COVSIM_MAX_MEMORY is --max-memory's fallback: a bad value is refused by run and sweep alike
// (exit 2, named, nothing touched), never replaced by the default; --max-memory wins over it.
TEST(Cli, MaxMemoryFallsBackOnTheEnvironmentAndABadValueIsRefused) {
  const fs::path base = fresh_temp_dir("cli_test_env");
  fs::create_directories(base);
  std::ofstream(base / "sweep.yaml") << "base: " << kSmall << "\naxes:\n  seed: [1, 2]\n";
  const std::string sweep = (base / "sweep.yaml").string();
  const std::string out = (base / "out").string();
  const std::string before = snapshot(base);
  {
    const ScopedEnv env("COVSIM_MAX_MEMORY", "abc");
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"run", kSmall, "--out", out, "--no-render"},
          std::vector<std::string>{"sweep", sweep, "--out", out},
          std::vector<std::string>{"sweep", sweep, "--out", out, "--dry-run"},
          std::vector<std::string>{"sweep", sweep, "--out", out, "--emit", "parallel",
                                   (base / "jobs.txt").string()}}) {
      const Result r = run(args);
      EXPECT_EQ(r.code, 2) << args.back() << "\n" << r.err;
      EXPECT_TRUE(has(r.err, "COVSIM_MAX_MEMORY: 'abc' is not a size")) << r.err;
      EXPECT_TRUE(has(r.err, "see 'covsim " + args.front() + " --help'")) << r.err;
    }
    EXPECT_EQ(run({"run", "--help"}).code, 0) << "help needs no valid environment";
    const Result given = run({"run", kSmall, "--out", out, "--no-render", "--max-memory", "100K"});
    EXPECT_EQ(given.code, 2);
    EXPECT_TRUE(has(given.err, "the limit of 102 kB (--max-memory)")) << given.err;
  }
  {
    const ScopedEnv env("COVSIM_MAX_MEMORY", "100K");
    const Result r = run({"run", kSmall, "--out", out, "--no-render"});
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(has(r.err, "the limit of 102 kB (COVSIM_MAX_MEMORY)")) << r.err;
    const Result s = run({"sweep", sweep, "--out", out, "--dry-run"});
    EXPECT_EQ(s.code, 2);
    EXPECT_TRUE(has(s.err, "the limit of 102 kB (COVSIM_MAX_MEMORY)")) << s.err;
  }
  EXPECT_EQ(snapshot(base), before);
  fs::remove_all(base);
}

TEST(Cli, BadSceneExitsTwoAndWritesNothing) {
  const fs::path out = fresh_temp_dir("cli_test_bad_scene");
  const Result r =
      run({"run", kSmall, "--out", out.string(), "--set", "sensing.range=-1", "--quiet"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("sensing.range"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  const Result missing = run({"run", "/nonexistent/scene.yaml", "--out", out.string()});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/scene.yaml"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, UnwritableOutputFailsCleanly) {
  const fs::path base = fresh_temp_dir("cli_test_unwritable");
  fs::create_directories(base);
  std::ofstream(base / "a_file") << "x";
  const fs::path out = base / "a_file" / "run";
  const Result r = run({"run", kSmall, "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("a_file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(base);
}

// Through the real binary: the outputs appear complete under their final name.
TEST(Cli, BinaryWritesACompleteRunFolder) {
  const fs::path base = fresh_temp_dir("cli_test_binary");
  fs::create_directories(base);
  const fs::path out = base / "run";
  const std::string cmd = std::string(COVSIM_BINARY) + " run " + kSmall + " --out " + out.string() +
                          " --duration 2 --seed 3 --quiet --set outputs.plots=false > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (const char* f :
       {"scene.yaml", "timeseries.csv", "global.csv", "events.csv", "modes.csv", "summary.json",
        "heatmap_final.png", "heatmap_t0001.png", "robot_0_final.png", "robot_1_final.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const std::string summary = read_file(out / "summary.json");
  for (const char* key : {"\"scene\"", "\"seed\": 3", "\"sim_time\": 2", "\"real_time_factor\"",
                          "\"final_uncovered_fraction\"", "\"time_to_covered\"", "\"violations\"",
                          "\"reachable\": {"}) {
    EXPECT_NE(summary.find(key), std::string::npos) << key << " in\n" << summary;
  }
  EXPECT_NE(summary.find("\"status\": \"complete\""), std::string::npos) << summary;
  // Every non-coverage state has its longest stretch (an object, or null if it never happened).
  const std::size_t longest = summary.find("\"longest_stretch\": {");
  ASSERT_NE(longest, std::string::npos) << summary;
  for (const char* state : {"avoid", "avoid_ahead", "rear_blocked", "to_waypoint", "turning",
                            "safety", "drive_limit", "deadlock", "outside"}) {
    EXPECT_NE(summary.find("\"" + std::string(state) + "\": ", longest), std::string::npos)
        << state << " in\n"
        << summary;
  }
  std::ifstream modes(out / "modes.csv");
  std::string header;
  std::getline(modes, header);
  EXPECT_EQ(header,
            "robot,state,start,end,duration,steps,u_min,u_max,omega_min,omega_max,wanted_u_min,"
            "wanted_u_max,excursion_max");
  for (std::string line; std::getline(modes, line);) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 12) << line;
  }
  // No staging folder is left beside it (in this test's own folder).
  for (const auto& e : fs::directory_iterator(base)) {
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  }
  fs::remove_all(base);
}

const std::vector<std::string> kQuick = {"--duration",          "0.2",        "--quiet", "--set",
                                         "outputs.plots=false", "--no-render"};

std::vector<std::string> run_args(const fs::path& out) {
  std::vector<std::string> a = {"run", kSmall, "--out", out.string()};
  a.insert(a.end(), kQuick.begin(), kQuick.end());
  return a;
}

TEST(Cli, OutRefusesWhatIsNotACovsimRunAndTouchesNothing) {
  const fs::path base = fresh_temp_dir("cli_test_refuse");
  fs::create_directories(base / "thesis");
  std::ofstream(base / "thesis" / "thesis.tex") << "\\chapter{One}";
  std::ofstream(base / "notes.txt") << "keep me";
  fs::create_symlink(base / "thesis", base / "link");
  const std::string before = snapshot(base);
  for (const fs::path& target :
       {base / "thesis", base / "notes.txt", base / "link", fs::path("/dev/null")}) {
    for (bool overwrite : {false, true}) {
      std::vector<std::string> a = run_args(target);
      if (overwrite) a.push_back("--overwrite");
      const Result r = run(a);
      EXPECT_EQ(r.code, 2) << target << "\n" << r.err;
      EXPECT_NE(r.err.find("refusing the output folder"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(target.string()), std::string::npos) << r.err;
    }
  }
  EXPECT_EQ(snapshot(base), before);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  fs::remove_all(base);
}

TEST(Cli, EmptyOutIsAUsageError) {
  std::vector<std::string> a = run_args("x");
  a[3] = "";
  const Result r = run(a);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

TEST(Cli, AnEarlierRunIsReplacedOnlyWithOverwrite) {
  const fs::path base = fresh_temp_dir("cli_test_overwrite");
  const fs::path out = base / "run";
  ASSERT_EQ(run(run_args(out)).code, 0);
  const std::string first = read_file(out / "timeseries.csv");
  const Result again = run(run_args(out));
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("--overwrite"), std::string::npos) << again.err;
  std::vector<std::string> a = run_args(out);
  a.insert(a.end(), {"--overwrite", "--seed", "5"});
  ASSERT_EQ(run(a).code, 0);
  EXPECT_NE(read_file(out / "summary.json").find("\"seed\": 5"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / ".covsim-run"));
  EXPECT_FALSE(first.empty());
  fs::remove_all(base);
}

TEST(Cli, DefaultFolderIsNamedBySceneSeedAndHash) {
  const fs::path base = fresh_temp_dir("cli_test_default");
  fs::create_directories(base);
  const std::string cmd =
      "cd " + base.string() + " && " + COVSIM_BINARY + " run " + kSmall +
      " --duration 0.2 --quiet --no-render --set outputs.plots=false --seed 7 > stdout.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_EQ(std::system(cmd.c_str()), 0);  // the same run again replaces its own folder
  std::vector<fs::path> runs;
  for (const auto& e : fs::directory_iterator(base / "output" / "small")) runs.push_back(e.path());
  ASSERT_EQ(runs.size(), 1u);
  const std::string name = runs[0].filename().string();
  EXPECT_EQ(name.rfind("7-", 0), 0u) << name;
  EXPECT_EQ(name.size(), 2u + 8u) << name;
  EXPECT_NE(read_file(base / "stdout.txt").find(runs[0].lexically_relative(base).string()),
            std::string::npos);
  // Another seed is another folder.
  const std::string other =
      "cd " + base.string() + " && " + COVSIM_BINARY + " run " + kSmall +
      " --duration 0.2 --quiet --no-render --set outputs.plots=false --seed 8 > /dev/null";
  ASSERT_EQ(std::system(other.c_str()), 0);
  EXPECT_EQ(
      std::distance(fs::directory_iterator(base / "output" / "small"), fs::directory_iterator()),
      2);
  fs::remove_all(base);
}

TEST(Cli, ScenesThatWouldNotFitInMemoryAreRefusedAtOnce) {
  const fs::path out = fresh_temp_dir("cli_test_memory");
  std::vector<std::string> a = run_args(out);
  a.insert(a.end(), {"--set", "grid.resolution=0.0001"});
  const Result r = run(a);
  EXPECT_EQ(r.code, 2);
  for (const char* part : {"small.yaml", "would need about", "GB", "grid.resolution",
                           "the limit of", "--max-memory"}) {
    EXPECT_NE(r.err.find(part), std::string::npos) << part << " in " << r.err;
  }
  std::vector<std::string> tight = run_args(out);
  tight.insert(tight.end(), {"--max-memory", "100K"});
  const Result t = run(tight);
  EXPECT_EQ(t.code, 2);
  EXPECT_NE(t.err.find("102 kB (--max-memory)"), std::string::npos) << t.err;
  for (const char* bad : {"lots", "-5G", "0", "1e400", "4X"}) {
    std::vector<std::string> b = run_args(out);
    b.insert(b.end(), {"--max-memory", bad});
    const Result br = run(b);
    EXPECT_EQ(br.code, 2) << bad;
    EXPECT_NE(br.err.find("--max-memory"), std::string::npos) << br.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace covsim
