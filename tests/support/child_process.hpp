// Child processes for tests that run the covsim binary, signal it and watch its run folder
// from outside.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace covsim {

// A child process started by fork and exec with stdout and stderr into a log and default
// signal handling (whatever this process inherited); killed at the end of its scope unless
// it was waited for, so that a failed test leaves no run behind.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::filesystem::path& log,
        const std::filesystem::path& cwd = {});
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  // Whether it has ended; its wait status then.
  std::optional<int> ended();
  // Its wait status, or nothing when it runs past `timeout_s` (the destructor then kills it).
  std::optional<int> wait(double timeout_s);

 private:
  pid_t pid_ = -1;
};

// `argv` to its end in `cwd` (this process's when empty), its output into `log`: the wait
// status, or -1 and a test failure showing the log when it runs past `timeout_s`.
int run_to_end(const std::vector<std::string>& argv, const std::filesystem::path& log,
               const std::filesystem::path& cwd = {}, double timeout_s = 60);

// The exit status in a wait status; -1 when a signal ended the process.
int exit_code(int status);

// Polls `done` every 2 ms for at most `timeout_s`: whether it came true.
bool poll_until(const std::function<bool()>& done, double timeout_s);

// A pid that no process has: a child's, after it was reaped.
pid_t dead_pid();

// The hidden staging folders `.<name>.partial-...` of the run folder `run`.
std::vector<std::filesystem::path> staging_of(const std::filesystem::path& run);

// True once the run into `run` has stepped long enough to push a full stdio buffer of
// timeseries rows to its staging folder.
bool stepping(const std::filesystem::path& run);

}  // namespace covsim
