// What every command shares: the suggestion for a mistyped name, and the one mapping from what
// a command throws to its exit status and message.
#include "covsim/app/command_line.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

#include "covsim/io/output_dir.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {
namespace {

const std::vector<std::string> kCommands = {"run",   "sweep",    "report",
                                            "clean", "defaults", "reference"};
const std::vector<std::string> kOptions = {
    "--out",     "--overwrite", "--skip-complete", "--set",        "--duration", "--seed",
    "--threads", "--no-render", "--device",        "--max-memory", "--quiet",    "--help"};

TEST(DidYouMean, FindsATypoOfACommandOrAnOption) {
  EXPECT_EQ(did_you_mean("rn", kCommands), "run");
  EXPECT_EQ(did_you_mean("swep", kCommands), "sweep");
  EXPECT_EQ(did_you_mean("raport", kCommands), "report");
  EXPECT_EQ(did_you_mean("defualts", kCommands), "defaults");
  EXPECT_EQ(did_you_mean("--duratoin", kOptions), "--duration");
  EXPECT_EQ(did_you_mean("--seeed", kOptions), "--seed");
  EXPECT_EQ(did_you_mean("--thread", kOptions), "--threads");
  EXPECT_EQ(did_you_mean("-quiet", kOptions), "--quiet");
  EXPECT_EQ(did_you_mean("--max", kOptions), "--max-memory") << "the start of a name";
}

TEST(DidYouMean, SuggestsNothingThatIsNotClose) {
  for (const char* word : {"fly", "x", "", "--", "--bogus", "--verbose", "simulate"}) {
    EXPECT_EQ(did_you_mean(word, kCommands), "") << word;
    EXPECT_EQ(did_you_mean(word, kOptions), "") << word;
  }
}

struct Said {
  int code;
  std::string err;
};

template <typename E>
Said status_of(const std::string& command, const E& e) {
  std::ostringstream err;
  const int code = exit_status(command, std::make_exception_ptr(e), err);
  return {code, err.str()};
}

TEST(ExitStatus, BadInputIsTwoAndTheCommandIsNamed) {
  const Said usage = status_of("run", UsageError("option --threads needs a value"));
  EXPECT_EQ(usage.code, 2);
  EXPECT_EQ(usage.err,
            "covsim run: option --threads needs a value\ncovsim run: see 'covsim run --help'\n");
  const Said top = status_of("", UsageError("unknown command 'rn'"));
  EXPECT_EQ(top.err, "covsim: unknown command 'rn'\ncovsim: see 'covsim --help'\n");
  const Said scene = status_of("sweep", SceneError("s.yaml:3: axes.seed: no values"));
  EXPECT_EQ(scene.code, 2);
  EXPECT_EQ(scene.err, "covsim sweep: s.yaml:3: axes.seed: no values\n");
  const Said input = status_of("report", BadInput("'x' does not exist"));
  EXPECT_EQ(input.code, 2);
  EXPECT_EQ(input.err, "covsim report: 'x' does not exist\n");
  const Said refused = status_of("run", OutputRefused("'/dev/null' is not a folder"));
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(refused.err, "covsim run: refusing the output folder: '/dev/null' is not a folder\n");
}

TEST(ExitStatus, AnythingElseIsAFailedRun) {
  const Said failed = status_of("run", std::runtime_error("disk full"));
  EXPECT_EQ(failed.code, 1);
  EXPECT_EQ(failed.err, "covsim run: error: disk full\n");
  const Said odd = status_of("clean", 42);
  EXPECT_EQ(odd.code, 1);
  EXPECT_NE(odd.err.find("covsim clean: error: "), std::string::npos) << odd.err;
}

}  // namespace
}  // namespace covsim
