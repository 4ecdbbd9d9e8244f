#include "io/output_dir.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::atomic<unsigned> g_counter{0};

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// `final` without a trailing separator, so that filename() and parent_path() mean something.
fs::path normalised(const fs::path& p) {
  fs::path n = p.lexically_normal();
  if (n.filename().empty() && n.has_parent_path()) n = n.parent_path();
  return n;
}

fs::path parent_or_dot(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

std::string pid_string() { return std::to_string(static_cast<long>(::getpid())); }

}  // namespace

StagedDir::StagedDir(fs::path final_dir) : final_(normalised(final_dir)) {
  const std::string name = final_.filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw std::runtime_error("invalid output folder " + quoted(final_dir) + ": it has no name");
  }
  const fs::path parent = parent_or_dot(final_);
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) {
    throw std::runtime_error("cannot create output folder " + quoted(parent) + ": " + ec.message());
  }
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const fs::path candidate =
        parent / ("." + name + ".partial-" + pid_string() + "-" + std::to_string(g_counter++));
    const bool created = fs::create_directory(candidate, ec);
    if (ec) {
      throw std::runtime_error("cannot create output folder " + quoted(candidate) + ": " +
                               ec.message());
    }
    if (created) {
      temp_ = candidate;
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder next to " + quoted(final_) +
                           ": too many leftovers named ." + name + ".partial-*");
}

StagedDir::~StagedDir() {
  if (committed_ || temp_.empty()) return;
  std::error_code ec;
  fs::remove_all(temp_, ec);  // best effort: a destructor never throws
}

void StagedDir::commit() {
  if (committed_) return;
  std::error_code ec;
  fs::path old;
  if (fs::exists(fs::symlink_status(final_, ec))) {
    old = parent_or_dot(final_) / ("." + final_.filename().string() + ".old-" + pid_string());
    fs::remove_all(old, ec);  // a leftover of an earlier crashed commit with the same pid
    fs::rename(final_, old, ec);
    if (ec) {
      throw std::runtime_error("cannot move the existing output folder " + quoted(final_) +
                               " aside to " + quoted(old) + ": " + ec.message());
    }
  }
  fs::rename(temp_, final_, ec);
  if (ec) {
    const std::string reason = ec.message();
    if (!old.empty()) {
      std::error_code back;
      fs::rename(old, final_, back);
    }
    throw std::runtime_error("cannot rename " + quoted(temp_) + " to " + quoted(final_) + ": " +
                             reason);
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);  // the new folder is in place; a leftover is harmless
}

void write_file_atomic(const fs::path& file, const std::string& content) {
  const fs::path parent = parent_or_dot(file);
  const fs::path tmp = parent / ("." + file.filename().string() + ".tmp-" + pid_string() + "-" +
                                 std::to_string(g_counter++));
  auto fail = [&](const std::string& what, int err) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + quoted(file) + ": " + what + ": " +
                             std::strerror(err));
  };
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) fail("cannot open " + quoted(tmp), errno);
  errno = 0;
  const std::size_t written = content.empty() ? 0 : std::fwrite(content.data(), 1, content.size(), f);
  if (written != content.size() || std::fflush(f) != 0 || std::ferror(f) != 0) {
    const int err = errno != 0 ? errno : EIO;
    std::fclose(f);
    fail("write failed", err);
  }
  if (std::fclose(f) != 0) fail("close failed", errno != 0 ? errno : EIO);
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    const std::string reason = ec.message();
    fs::remove(tmp, ec);
    throw std::runtime_error("cannot write " + quoted(file) + ": rename from " + quoted(tmp) +
                             " failed: " + reason);
  }
}

}  // namespace covsim
