#include "support/child_process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <system_error>
#include <thread>

#include "support/files.hpp"

namespace covsim {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

Child::Child(const std::vector<std::string>& argv, const fs::path& log, const fs::path& cwd) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string log_path = log.string(), dir = cwd.string();
  pid_ = ::fork();
  if (pid_ == 0) {
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    if (!dir.empty() && ::chdir(dir.c_str()) != 0) ::_exit(126);
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    ::execv(args[0], args.data());
    ::_exit(127);
  }
}

Child::~Child() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

std::optional<int> Child::ended() {
  int status = 0;
  if (pid_ <= 0 || ::waitpid(pid_, &status, WNOHANG) != pid_) return std::nullopt;
  pid_ = -1;
  return status;
}

std::optional<int> Child::wait(double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    if (const std::optional<int> s = ended()) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::nullopt;
}

int run_to_end(const std::vector<std::string>& argv, const fs::path& log, const fs::path& cwd,
               double timeout_s) {
  Child child(argv, log, cwd);
  const std::optional<int> status = child.wait(timeout_s);
  EXPECT_TRUE(status.has_value()) << fs::path(argv.at(0)).filename().string()
                                  << " did not finish:\n"
                                  << read_file(log);
  return status.value_or(-1);
}

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

bool poll_until(const std::function<bool()>& done, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

std::vector<fs::path> staging_of(const fs::path& run) {
  std::vector<fs::path> found;
  std::error_code ec;
  const std::string prefix = "." + run.filename().string() + ".partial-";
  for (const auto& e : fs::directory_iterator(run.parent_path(), ec)) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) found.push_back(e.path());
  }
  return found;
}

bool stepping(const fs::path& run) {
  for (const fs::path& s : staging_of(run)) {
    std::error_code ec;
    const auto size = fs::file_size(s / "timeseries.csv", ec);
    if (!ec && size >= 8192) return true;
  }
  return false;
}

}  // namespace covsim
