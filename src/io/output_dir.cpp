#include "io/output_dir.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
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

// This host's name as a file-name-safe word: staging folders carry it, so that a run never
// judges a process of another host sharing the file system (a cluster) by its own pid table.
const std::string& host_word() {
  static const std::string word = [] {
    char buf[256] = {};
    if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return std::string("host");
    std::string w(buf);
    for (char& c : w) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    return w;
  }();
  return word;
}

std::string staging_tag() { return host_word() + "-" + pid_string(); }

bool process_gone(long pid) {
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// The pid in a leftover's name written by this host, or -1 when it is not one of ours:
// `.<name>.partial-<host>-<pid>-<n>` or `.<name>.old-<host>-<pid>`.
long leftover_pid(const std::string& file) {
  if (file.empty() || file[0] != '.') return -1;
  for (const std::string kind : {".partial-", ".old-"}) {
    const std::string mark = kind + host_word() + "-";
    const std::size_t at = file.rfind(mark);
    if (at == std::string::npos) continue;
    const std::string rest = file.substr(at + mark.size());
    const std::size_t dash = rest.find('-');
    const std::string digits = kind == ".old-" ? rest : rest.substr(0, dash);
    if (kind == ".partial-" && dash == std::string::npos) continue;
    if (digits.empty() || digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      continue;
    }
    return std::stol(digits);
  }
  return -1;
}

std::string read_small_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string s(256, '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

// Whether `dir` is a folder (not a link) holding the marker of `kind`.
bool is_marked_folder(const fs::path& dir, const FolderKind& kind) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return false;
  const fs::path marker = dir / kind.marker;
  if (!fs::is_regular_file(fs::symlink_status(marker, ec))) return false;
  return read_small_file(marker).rfind(std::string("covsim ") + kind.noun + "\n", 0) == 0;
}

}  // namespace

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::complete:
      return "complete";
    case RunStatus::interrupted:
      return "interrupted";
    case RunStatus::failed:
      return "failed";
  }
  return "failed";
}

bool is_run_folder(const fs::path& dir) { return is_marked_folder(dir, kRunFolder); }

std::string output_refusal(const fs::path& dir, bool replace_run, const FolderKind& kind) {
  if (dir.empty()) return "the output path is empty";
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (st.type() == fs::file_type::not_found) return {};
  if (ec) return quoted(dir) + " cannot be examined: " + ec.message();
  switch (st.type()) {
    case fs::file_type::directory:
      break;
    case fs::file_type::symlink:
      return quoted(dir) + " is a symbolic link; name the folder itself";
    case fs::file_type::regular:
      return quoted(dir) + " is a file, not a folder";
    default:
      return quoted(dir) + " is a device, pipe or socket, not a folder";
  }
  if (is_marked_folder(dir, kind)) {
    if (replace_run) return {};
    return quoted(dir) + " holds an earlier covsim " + kind.noun +
           "; pass --overwrite to replace it, or name another folder";
  }
  const bool empty = fs::is_empty(dir, ec);
  if (ec) return quoted(dir) + " cannot be read: " + ec.message();
  if (empty) return {};
  return quoted(dir) + " is a folder that is not a covsim " + kind.noun + " (it has no " +
         kind.marker + " marker): covsim replaces only its own " + kind.noun +
         " folders; name a new or empty folder";
}

std::optional<RunMarker> read_run_marker(const fs::path& dir) {
  if (!is_run_folder(dir)) return std::nullopt;
  const std::string text = read_small_file(dir / kRunMarker);
  RunMarker m;
  auto value_of = [&text](const std::string& key) -> std::string {
    const std::string mark = "\n" + key + ": ";
    const std::size_t at = text.find(mark);
    if (at == std::string::npos) return {};
    const std::size_t from = at + mark.size();
    return text.substr(from, text.find('\n', from) - from);
  };
  const std::string status = value_of("status");
  for (RunStatus s : {RunStatus::complete, RunStatus::interrupted, RunStatus::failed}) {
    if (status == to_string(s)) m.status = s;
  }
  m.scene_hash = value_of("scene_hash");
  return m;
}

std::vector<fs::path> remove_stale_staging(const fs::path& parent, bool dry_run) {
  std::error_code ec;
  fs::directory_iterator it(parent, ec);
  std::vector<fs::path> removed;
  if (ec) return removed;
  for (const fs::directory_entry& e : it) {
    const long pid = leftover_pid(e.path().filename().string());
    if (pid < 0 || !fs::is_directory(e.symlink_status(ec)) || !process_gone(pid)) continue;
    const std::string file = e.path().filename().string();
    const std::size_t old_at = file.rfind(".old-");
    if (old_at != std::string::npos && old_at > 1) {
      // A previous run moved aside by a commit that died before the swap: it is the only
      // copy, so it goes back where it was if nothing took its place.
      const fs::path original = parent / file.substr(1, old_at - 1);
      std::error_code back;
      if (!fs::exists(fs::symlink_status(original, back))) {
        if (dry_run) continue;
        fs::rename(e.path(), original, back);
        if (!back) continue;
      }
    }
    if (dry_run) {
      removed.push_back(e.path());
      continue;
    }
    std::error_code rm;
    fs::remove_all(e.path(), rm);
    if (!rm) removed.push_back(e.path());
  }
  return removed;
}

StagedDir::StagedDir(fs::path final_dir, bool replace_run, const FolderKind& kind)
    : final_(normalised(final_dir)), replace_run_(replace_run), kind_(kind) {
  const std::string name = final_.filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw OutputRefused("invalid output folder " + quoted(final_dir) + ": it has no name");
  }
  if (const std::string why = output_refusal(final_, replace_run, kind_); !why.empty())
    throw OutputRefused(why);
  const fs::path parent = parent_or_dot(final_);
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) {
    throw std::runtime_error("cannot create output folder " + quoted(parent) + ": " + ec.message());
  }
  remove_stale_staging(parent);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const fs::path candidate =
        parent / ("." + name + ".partial-" + staging_tag() + "-" + std::to_string(g_counter++));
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

void StagedDir::commit(RunStatus status, const std::string& scene_hash) {
  if (committed_) return;
  std::string marker =
      std::string("covsim ") + kind_.noun + "\nstatus: " + to_string(status) + "\n";
  if (!scene_hash.empty()) marker += "scene_hash: " + scene_hash + "\n";
  write_file_atomic(temp_ / kind_.marker, marker);
  // Checked again: the target may have changed since the run started.
  if (const std::string why = output_refusal(final_, replace_run_, kind_); !why.empty())
    throw OutputRefused(why);
  std::error_code ec;
  fs::path old;
  if (fs::exists(fs::symlink_status(final_, ec))) {
    old = parent_or_dot(final_) / ("." + final_.filename().string() + ".old-" + staging_tag());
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
  const std::size_t written =
      content.empty() ? 0 : std::fwrite(content.data(), 1, content.size(), f);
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
