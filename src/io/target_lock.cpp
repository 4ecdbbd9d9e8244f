#include "covsim/io/target_lock.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "covsim/io/output_dir.hpp"
#include "covsim/io/process_identity.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// The locks this process holds, as C strings a signal handler may unlink.
constexpr int kSlots = 16;
constexpr std::size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
volatile sig_atomic_t g_used[kSlots];
std::mutex g_slots_mutex;

void remember(const fs::path& p) {
  const std::string s = p.string();
  if (s.size() >= kPathMax) return;  // still released by the destructor, only not by a signal
  const std::lock_guard<std::mutex> lock(g_slots_mutex);
  for (int i = 0; i < kSlots; ++i) {
    if (g_used[i] == 0) {
      std::memcpy(g_paths[i], s.c_str(), s.size() + 1);
      g_used[i] = 1;
      return;
    }
  }
}

void forget(const fs::path& p) {
  const std::string s = p.string();
  const std::lock_guard<std::mutex> lock(g_slots_mutex);
  for (int i = 0; i < kSlots; ++i) {
    if (g_used[i] != 0 && s == g_paths[i]) {
      g_used[i] = 0;
      return;
    }
  }
}

struct LockOwner {
  std::string host;
  long pid = -1;
};

std::string lock_text() {
  return "covsim lock\nhost: " + host_word() + "\npid: " + std::to_string(::getpid()) + "\n";
}

// Who holds the lock file `p`, or nothing when it is not a covsim lock; `text` gets its text.
bool read_owner(const fs::path& p, LockOwner& owner, std::string& text) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  text = s.str();
  std::istringstream lines(text);
  std::string first, host, pid;
  std::getline(lines, first);
  std::getline(lines, host);
  std::getline(lines, pid);
  if (first != "covsim lock" || host.rfind("host: ", 0) != 0 || pid.rfind("pid: ", 0) != 0)
    return false;
  owner.host = host.substr(6);
  try {
    owner.pid = std::stol(pid.substr(5));
  } catch (const std::exception&) {
    return false;
  }
  return owner.pid > 0;
}

}  // namespace

fs::path lock_path_of(const fs::path& target) {
  fs::path t = target.lexically_normal();
  if (t.filename().empty() && t.has_parent_path()) t = t.parent_path();
  const fs::path parent = t.has_parent_path() ? t.parent_path() : fs::path(".");
  return parent / ("." + t.filename().string() + ".lock");
}

TargetLock::TargetLock(const fs::path& target) : path_(lock_path_of(target)) {
  const std::string mine = lock_text();
  for (int attempt = 0; attempt < 5; ++attempt) {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const ssize_t n = ::write(fd, mine.data(), mine.size());
      const int werr = errno;
      ::close(fd);
      if (n != static_cast<ssize_t>(mine.size())) {
        ::unlink(path_.c_str());
        throw std::runtime_error("cannot write the lock " + quoted(path_) + ": " +
                                 std::strerror(n < 0 ? werr : ENOSPC));
      }
      held_ = true;
      remember(path_);
      return;
    }
    if (errno != EEXIST)
      throw std::runtime_error("cannot create the lock " + quoted(path_) + " of " + quoted(target) +
                               ": " + std::strerror(errno));
    LockOwner owner;
    std::string text;
    if (!read_owner(path_, owner, text)) {
      std::error_code ec;
      if (!fs::exists(fs::symlink_status(path_, ec))) continue;  // released meanwhile
      throw OutputRefused(quoted(path_) + " is in the way of the lock of " + quoted(target) +
                          " and is not a covsim lock: remove it if it is not yours");
    }
    if (owner.host != host_word())
      throw OutputRefused(quoted(target) + " is locked by pid " + std::to_string(owner.pid) +
                          " on host " + owner.host + " (" + quoted(path_) +
                          "); if no covsim run is alive there, remove the lock");
    if (!process_gone(owner.pid))
      throw OutputRefused("another covsim process (pid " + std::to_string(owner.pid) +
                          ") is writing " + quoted(target) +
                          ": wait for it to end, or name another output folder");
    // A stale lock: moved aside first, so that two processes taking it over at once cannot
    // both remove the one lock and both go on.
    const fs::path aside = path_.string() + ".stale-" + std::to_string(::getpid());
    if (::rename(path_.c_str(), aside.c_str()) != 0) continue;
    LockOwner moved;
    std::string moved_text;
    if (read_owner(aside, moved, moved_text) && moved_text == text) {
      ::unlink(aside.c_str());
    } else if (::link(aside.c_str(), path_.c_str()) == 0) {
      ::unlink(aside.c_str());  // a fresh lock was taken meanwhile: put it back
    }
  }
  throw OutputRefused("cannot take the lock " + quoted(path_) + " of " + quoted(target) +
                      ": other processes keep taking it");
}

TargetLock::~TargetLock() { release(); }

void TargetLock::release() {
  if (!held_) return;
  held_ = false;
  forget(path_);
  LockOwner owner;
  std::string text;
  // Only our own lock: a user who removed it and a run that took it since keep theirs.
  if (read_owner(path_, owner, text) && text == lock_text()) ::unlink(path_.c_str());
}

void release_locks_for_exit() noexcept {
  for (int i = 0; i < kSlots; ++i) {
    if (g_used[i] != 0) ::unlink(g_paths[i]);
  }
}

bool is_stale_lock(const fs::path& file) {
  LockOwner owner;
  std::string text;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec))) return false;
  return read_owner(file, owner, text) && owner.host == host_word() && process_gone(owner.pid);
}

}  // namespace covsim
