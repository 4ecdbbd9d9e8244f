// What the sweep tests (sweep_*_test.cpp) share: a fresh folder per test in which `covsim`
// runs, sweep files of the small scene, and the emitted Slurm script checked by bash -n.
#pragma once

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "covsim/io/output_dir.hpp"
#include "support/child_process.hpp"
#include "support/files.hpp"

namespace covsim::sweep_test {

namespace fs = std::filesystem;

inline const std::string kSmall = std::string(COVSIM_TEST_DIR) + "/scenes/small.yaml";
inline const std::string kPaper = std::string(COVSIM_SOURCE_DIR) + "/scenes/panagou2015.yaml";

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

inline std::optional<RunStatus> status_of(const fs::path& run) {
  const std::optional<RunMarker> m = read_run_marker(run);
  if (!m) return std::nullopt;
  return m->status;
}

// Each path below `dir` (logs aside) with its mtime: to show that a re-run touched nothing.
inline std::map<std::string, std::int64_t> mtimes(const fs::path& dir) {
  std::map<std::string, std::int64_t> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    struct stat st {};
    ::lstat(e.path().c_str(), &st);
    out[e.path().string()] =
        static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  }
  return out;
}

// A fresh folder per test, removed afterwards; sweeps run in it as their current folder.
class SweepTest : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = root_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // A sweep of the small scene, 2 s a run, over `axes` (YAML lines under `axes:`).
  fs::path small_sweep(const std::string& name, const std::string& axes,
                       const std::string& duration = "2") const {
    return write(name + ".yaml", "name: " + name + "\nbase: " + kSmall +
                                     "\nset:\n  time.duration: " + duration +
                                     "\n  outputs.plots: false\n  render.enabled: false\n"
                                     "axes:\n" +
                                     axes);
  }
  // `covsim args...` in root_ to its end: the wait status; its output goes to `log_name`.
  int covsim(const std::vector<std::string>& args, const std::string& log_name = "covsim.log",
             double timeout_s = 60) const {
    std::vector<std::string> argv{COVSIM_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_to_end(argv, root_ / log_name, root_, timeout_s);
  }
  std::string log(const std::string& log_name = "covsim.log") const {
    return read_file(root_ / log_name);
  }
  // `covsim sweep FILE --out OUT --emit slurm SCRIPT` (and --overwrite), which must exit 0 with
  // a script that `bash -n` passes: its text in `text`.
  ::testing::AssertionResult emit_slurm(const fs::path& file, const fs::path& out,
                                        const fs::path& script, std::string& text,
                                        bool overwrite = false) const {
    std::vector<std::string> args{"sweep",  file.string(), "--out",        out.string(),
                                  "--emit", "slurm",       script.string()};
    if (overwrite) args.push_back("--overwrite");
    const int code = exit_code(covsim(args));
    if (code != 0)
      return ::testing::AssertionFailure() << "covsim sweep --emit slurm: exit " << code << "\n"
                                           << log();
    text = read_file(script);
    if (std::system(("bash -n '" + script.string() + "'").c_str()) != 0)
      return ::testing::AssertionFailure() << "bash -n refuses " << script << ":\n" << text;
    return ::testing::AssertionSuccess();
  }

  const TempDir temp_{"sweep_test_" + test_name()};
  const fs::path root_ = temp_.path();
};

}  // namespace covsim::sweep_test
