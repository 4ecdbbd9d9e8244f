#include "covsim/app/sweep_runner.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "covsim/app/interrupt.hpp"
#include "covsim/app/sweep_folder.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

struct Child {
  pid_t pid = -1;
  std::size_t run = 0;
};

// Starts argv with stdout and stderr appended to `log`, in its own process group (so that Ctrl-C
// reaches the sweep alone, which forwards it once), and stopped by SIGTERM if the sweep dies.
pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0)
    throw std::runtime_error(std::string("cannot start a run: fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(143);
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

class SweepProgress {
 public:
  SweepProgress(std::ostream& err, bool quiet, std::string name, std::size_t total)
      : err_(err),
        quiet_(quiet),
        tty_(::isatty(STDERR_FILENO) != 0),
        name_(std::move(name)),
        total_(total) {}
  void show(std::size_t done, std::size_t skipped, std::size_t failed, std::size_t running,
            bool force = false) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const bool changed = done != last_done_ || running != last_running_;
    if (!changed && !(force && tty_) && now - last_ < std::chrono::seconds(tty_ ? 1 : 30)) return;
    last_ = now;
    last_done_ = done;
    last_running_ = running;
    const long secs =
        static_cast<long>(std::chrono::duration_cast<std::chrono::seconds>(now - start_).count());
    std::ostringstream line;
    line << "sweep " << name_ << ": " << done << "/" << total_ << " done (" << skipped
         << " skipped, " << failed << " failed), " << running << " running, " << secs << " s";
    if (tty_) {
      err_ << '\r' << line.str() << "\033[K" << (force ? "\n" : "") << std::flush;
    } else {
      err_ << line.str() << '\n' << std::flush;
    }
  }

 private:
  std::ostream& err_;
  bool quiet_, tty_;
  std::string name_;
  std::size_t total_;
  std::size_t last_done_ = static_cast<std::size_t>(-1);
  std::size_t last_running_ = static_cast<std::size_t>(-1);
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

int run_sweep_locally(const SweepPlan& plan, const fs::path& binary, const LocalSweep& how,
                      std::ostream& out, std::ostream& err) {
  std::vector<std::size_t> queue;
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (!how.rerun && run_is_complete(plan.runs[i]))
      ++skipped;
    else
      queue.push_back(i);
  }
  std::reverse(queue.begin(), queue.end());  // popped from the back: in the file's order
  InterruptGuard guard(false);
  std::vector<Child> running;
  std::vector<std::size_t> failed, interrupted;
  std::size_t done = skipped, complete = 0;
  int forwarded = 0;
  SweepProgress progress(err, how.quiet, plan.spec.name, plan.runs.size());
  progress.show(done, skipped, failed.size(), running.size(), true);
  while ((!queue.empty() && interrupt_signal() == 0) || !running.empty()) {
    // Each signal the sweep gets, every run gets once: the first stops them after their
    // step (they save, marked interrupted), a second at once.
    while (forwarded < interrupt_count()) {
      ++forwarded;
      for (const Child& c : running) ::kill(c.pid, interrupt_signal());
    }
    while (interrupt_signal() == 0 && !queue.empty() &&
           static_cast<int>(running.size()) < how.jobs) {
      const std::size_t i = queue.back();
      queue.pop_back();
      running.push_back({spawn(run_command(plan, plan.runs[i], binary, how.threads, how.rerun),
                               run_log(plan, plan.runs[i])),
                         i});
    }
    progress.show(done, skipped, failed.size(), running.size());
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    const auto it = std::find_if(running.begin(), running.end(),
                                 [pid](const Child& c) { return c.pid == pid; });
    if (it == running.end()) continue;
    const std::size_t i = it->run;
    running.erase(it);
    ++done;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (code == 0) {
      ++complete;
    } else if (code == 128 + SIGINT || code == 128 + SIGTERM) {
      interrupted.push_back(i);
    } else {
      failed.push_back(i);
      if (!how.quiet) {
        err << (::isatty(STDERR_FILENO) ? "\r\033[K" : "") << "covsim sweep: run "
            << plan.runs[i].name << " failed (exit " << code
            << "); its log: " << run_log(plan, plan.runs[i]).string() << '\n';
      }
    }
  }
  progress.show(done, skipped, failed.size(), 0, true);
  out << "covsim: sweep " << plan.spec.name << ": " << runs_word(plan.runs.size()) << ": "
      << complete + skipped << " complete (" << skipped << " skipped as complete before), "
      << failed.size() << " failed, " << interrupted.size() << " interrupted, " << queue.size()
      << " not started; folders in " << plan.out.string() << '\n';
  for (std::size_t i : failed)
    out << "  failed: " << plan.runs[i].name << " (log " << run_log(plan, plan.runs[i]).string()
        << ")\n";
  if (interrupt_signal() != 0) return 128 + interrupt_signal();
  return failed.empty() && interrupted.empty() ? 0 : 1;
}

}  // namespace covsim
