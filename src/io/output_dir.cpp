#include "covsim/io/output_dir.hpp"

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

#include "covsim/io/folder_manifest.hpp"
#include "covsim/io/process_identity.hpp"
#include "covsim/io/target_lock.hpp"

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

std::string staging_tag() { return host_word() + "-" + pid_string(); }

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

// A marker's text: its manifest lists every file of the folder, so it may be long; a file
// beyond 256 MiB is not a marker covsim wrote. `limit` reads only the first bytes.
std::string read_marker_text(const fs::path& p, std::uintmax_t limit = std::uintmax_t{256} << 20) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(p, ec);
  if (ec || size > (std::uintmax_t{256} << 20)) return {};
  std::ifstream in(p, std::ios::binary);
  std::string s(static_cast<std::size_t>(std::min(size, limit)), '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

std::string first_line(const std::string& kind_noun) { return "covsim " + kind_noun + "\n"; }

// Whether `dir` is a folder (not a link) holding the marker of `kind`.
bool is_marked_folder(const fs::path& dir, const FolderKind& kind) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return false;
  const fs::path marker = dir / kind.marker;
  if (!fs::is_regular_file(fs::symlink_status(marker, ec))) return false;
  return read_marker_text(marker, 64).rfind(first_line(kind.noun), 0) == 0;
}

std::string value_of(const std::string& text, const std::string& key) {
  const std::string mark = "\n" + key + ": ";
  const std::size_t at = text.find(mark);
  if (at == std::string::npos) return {};
  const std::size_t from = at + mark.size();
  return text.substr(from, text.find('\n', from) - from);
}

std::optional<RunStatus> parse_status(const std::string& word) {
  for (RunStatus s : {RunStatus::complete, RunStatus::interrupted, RunStatus::failed}) {
    if (word == to_string(s)) return s;
  }
  return std::nullopt;
}

constexpr const char* kHowToProceed =
    ": covsim removes only what it wrote itself; move that out of the folder, or remove the "
    "folder yourself, or name another folder";

// The staging marker's text for the staging folder named `folder`.
std::string staging_marker_text(const std::string& folder) {
  return first_line("staging") + "folder: " + folder + "\nhost: " + host_word() +
         "\npid: " + pid_string() + "\n";
}

// Whether `dir` is a staging folder covsim made under this very name on this host for `pid`.
bool is_own_staging(const fs::path& dir, long pid) {
  const fs::path marker = dir / kStagingMarker;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(marker, ec))) return false;
  const std::string text = read_marker_text(marker, 4096);
  return text.rfind(first_line("staging"), 0) == 0 &&
         value_of(text, "folder") == dir.filename().string() &&
         value_of(text, "host") == host_word() && value_of(text, "pid") == std::to_string(pid);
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

FolderCheck check_folder(const fs::path& dir, const FolderKind& kind) {
  using S = FolderCheck::State;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (st.type() == fs::file_type::not_found) return {S::absent, {}};
  if (ec) return {S::not_folder, quoted(dir) + " cannot be examined: " + ec.message()};
  switch (st.type()) {
    case fs::file_type::directory:
      break;
    case fs::file_type::symlink:
      return {S::not_folder, quoted(dir) + " is a symbolic link; name the folder itself"};
    case fs::file_type::regular:
      return {S::not_folder, quoted(dir) + " is a file, not a folder"};
    default:
      return {S::not_folder, quoted(dir) + " is a device, pipe or socket, not a folder"};
  }
  if (!is_marked_folder(dir, kind)) {
    const bool empty = fs::is_empty(dir, ec);
    if (ec) return {S::unmarked, quoted(dir) + " cannot be read: " + ec.message()};
    if (empty) return {S::empty, {}};
    return {S::unmarked, quoted(dir) + " is a folder that is not a covsim " + kind.noun +
                             " (it has no " + kind.marker +
                             " marker): covsim replaces only its own " + kind.noun +
                             " folders; name a new or empty folder"};
  }
  const std::string text = read_marker_text(dir / kind.marker);
  const std::string marker = quoted(dir / kind.marker);
  const std::string status = value_of(text, "status");
  if (!parse_status(status))
    return {S::damaged, marker + " says status '" + status +
                            "', which covsim never writes: it is not covsim's marker (forged or "
                            "damaged) and nothing in " +
                            quoted(dir) + " is removed" + kHowToProceed};
  const std::optional<Manifest> manifest = parse_manifest(text);
  if (!manifest)
    return {S::damaged, marker +
                            " lists no manifest of the files covsim wrote (forged, damaged, or "
                            "written before covsim kept one), so nothing in " +
                            quoted(dir) + " is removed" + kHowToProceed};
  FolderMismatch m;
  try {
    m = compare_folder(dir, *manifest, kind.marker);
  } catch (const std::exception& e) {
    return {S::damaged, e.what()};
  }
  switch (m.kind) {
    case FolderMismatch::Kind::none:
      return {S::owned, {}};
    case FolderMismatch::Kind::damaged:
      return {S::damaged,
              marker + " does not match its folder (" + m.reason +
                  "): it is not taken for covsim's (forged or damaged) and nothing in " +
                  quoted(dir) + " is removed" + kHowToProceed};
    case FolderMismatch::Kind::foreign:
      break;
  }
  return {S::foreign, quoted(dir) + " holds " + m.reason + kHowToProceed};
}

void remove_owned_folder(const fs::path& dir, const FolderKind& kind) {
  const FolderCheck c = check_folder(dir, kind);
  if (c.state != FolderCheck::State::owned)
    throw OutputRefused(c.reason.empty() ? quoted(dir) + " is not a covsim " + kind.noun
                                         : c.reason);
  const std::optional<Manifest> m = parse_manifest(read_marker_text(dir / kind.marker));
  if (!m) throw OutputRefused(quoted(dir / kind.marker) + " changed while being read");
  remove_listed(dir, *m, kind.marker);
}

std::string output_refusal(const fs::path& dir, bool replace_run, const FolderKind& kind) {
  if (dir.empty()) return "the output path is empty";
  using S = FolderCheck::State;
  const FolderCheck c = check_folder(dir, kind);
  switch (c.state) {
    case S::absent:
    case S::empty:
      return {};
    case S::owned:
      if (replace_run) return {};
      return quoted(dir) + " holds an earlier covsim " + kind.noun +
             "; pass --overwrite to replace it, or name another folder";
    default:
      return c.reason;
  }
}

std::optional<RunMarker> read_run_marker(const fs::path& dir) {
  if (!is_run_folder(dir)) return std::nullopt;
  const std::string text = read_marker_text(dir / kRunMarker, 4096);
  const std::optional<RunStatus> status = parse_status(value_of(text, "status"));
  if (!status) return std::nullopt;
  return RunMarker{*status, value_of(text, "scene_hash")};
}

std::string describe(const LeftoverAction& a, bool dry_run) {
  using K = LeftoverAction::Kind;
  const char* verb = a.kind == K::remove    ? (dry_run ? "would remove " : "removed ")
                     : a.kind == K::restore ? (dry_run ? "would restore " : "restored ")
                                            : (dry_run ? "would skip " : "skipped ");
  std::string s = verb + a.path.string();
  if (a.kind == K::restore) s += " to " + a.to.string();
  return s + " (" + a.why + ")";
}

std::vector<LeftoverAction> stale_leftovers(const fs::path& parent, bool dry_run) {
  using K = LeftoverAction::Kind;
  std::error_code ec;
  fs::directory_iterator it(parent, ec);
  std::vector<LeftoverAction> out;
  if (ec) return out;
  std::vector<fs::path> names;
  for (const fs::directory_entry& e : it) names.push_back(e.path());
  std::sort(names.begin(), names.end());
  for (const fs::path& p : names) {
    const std::string file = p.filename().string();
    if (file.size() > 6 && file[0] == '.' && file.compare(file.size() - 5, 5, ".lock") == 0) {
      if (!is_stale_lock(p)) continue;
      std::error_code rm;
      if (!dry_run) fs::remove(p, rm);
      out.push_back({rm ? K::skip : K::remove,
                     p,
                     {},
                     rm ? "cannot remove it: " + rm.message() : "lock of a dead run"});
      continue;
    }
    const long pid = leftover_pid(file);
    if (pid < 0 || !process_gone(pid)) continue;
    const bool is_dir = fs::is_directory(fs::symlink_status(p, ec));
    const std::size_t old_at = file.rfind(".old-");
    const bool old =
        old_at != std::string::npos && old_at > 1 && file.find(".partial-") == std::string::npos;
    if (!old) {
      if (!is_dir || !is_own_staging(p, pid)) {
        out.push_back({K::skip,
                       p,
                       {},
                       "named like a staging folder of a dead run, but without covsim's " +
                           std::string(kStagingMarker) + " marker naming it: not covsim's"});
        continue;
      }
      std::error_code rm;
      if (!dry_run) fs::remove_all(p, rm);
      out.push_back({rm ? K::skip : K::remove,
                     p,
                     {},
                     rm ? "cannot remove it: " + rm.message() : "staging folder of a dead run"});
      continue;
    }
    // A previous folder moved aside by a commit that died before the swap: it is the only
    // copy, so it goes back where it was if nothing took its place.
    const FolderKind* kind = nullptr;
    for (const FolderKind* k : {&kRunFolder, &kReportFolder}) {
      if (check_folder(p, *k).state == FolderCheck::State::owned) kind = k;
    }
    if (kind == nullptr) {
      const FolderCheck c = check_folder(p, kRunFolder);
      out.push_back({K::skip,
                     p,
                     {},
                     "named like a folder a dead commit moved aside, but not a covsim folder "
                     "that holds exactly what its marker lists" +
                         (c.reason.empty() ? std::string() : ": " + c.reason)});
      continue;
    }
    const fs::path original = parent / file.substr(1, old_at - 1);
    std::error_code probe, back;
    if (!fs::exists(fs::symlink_status(original, probe))) {
      if (!dry_run) fs::rename(p, original, back);
      out.push_back({back ? K::skip : K::restore, p, original,
                     back ? "cannot restore it: " + back.message()
                          : std::string("the earlier ") + kind->noun +
                                " a dead commit moved aside, back under its name"});
      continue;
    }
    std::string failed;
    if (!dry_run) {
      try {
        remove_owned_folder(p, *kind);
      } catch (const std::exception& e) {
        failed = e.what();
      }
    }
    out.push_back({failed.empty() ? K::remove : K::skip,
                   p,
                   {},
                   failed.empty() ? std::string("an earlier ") + kind->noun +
                                        " a dead commit moved aside; its name holds a newer one"
                                  : "cannot remove it: " + failed});
  }
  return out;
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
  lock_ = std::make_unique<TargetLock>(final_);
  // Checked again under the lock: the folder may have changed before it was taken.
  if (const std::string why = output_refusal(final_, replace_run, kind_); !why.empty())
    throw OutputRefused(why);
  stale_leftovers(parent);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const std::string staged_name =
        "." + name + ".partial-" + staging_tag() + "-" + std::to_string(g_counter++);
    const fs::path candidate = parent / staged_name;
    const bool created = fs::create_directory(candidate, ec);
    if (ec) {
      throw std::runtime_error("cannot create output folder " + quoted(candidate) + ": " +
                               ec.message());
    }
    if (created) {
      temp_ = candidate;
      write_file_atomic(temp_ / kStagingMarker, staging_marker_text(staged_name));
      return;
    }
  }
  throw std::runtime_error("cannot create a temporary folder next to " + quoted(final_) +
                           ": too many leftovers named ." + name + ".partial-*");
}

StagedDir::~StagedDir() {
  if (committed_ || temp_.empty()) return;
  std::error_code ec;
  fs::remove_all(temp_, ec);  // our own staging folder; best effort: a destructor never throws
}

std::string StagedDir::commit(RunStatus status, const std::string& scene_hash) {
  if (committed_) return {};
  std::error_code ec;
  fs::remove(temp_ / kStagingMarker, ec);
  std::string marker = first_line(kind_.noun) + "status: " + to_string(status) + "\n";
  if (!scene_hash.empty()) marker += "scene_hash: " + scene_hash + "\n";
  marker += manifest_lines(scan_folder(temp_, kind_.marker));
  write_file_atomic(temp_ / kind_.marker, marker);
  // Checked again: the target may have changed since the run started.
  if (const std::string why = output_refusal(final_, replace_run_, kind_); !why.empty())
    throw OutputRefused(why);
  fs::path old;
  if (fs::exists(fs::symlink_status(final_, ec))) {
    old = parent_or_dot(final_) / ("." + final_.filename().string() + ".old-" + staging_tag());
    if (fs::exists(fs::symlink_status(old, ec)))
      throw std::runtime_error("cannot move the existing output folder " + quoted(final_) +
                               " aside: " + quoted(old) + " is in the way");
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
  lock_.reset();
  if (old.empty()) return {};
  if (fs::is_empty(old, ec) && !ec) {
    fs::remove(old, ec);  // an empty folder was the target
    return {};
  }
  try {
    remove_owned_folder(old, kind_);
  } catch (const std::exception& e) {
    return "the earlier folder was kept as " + quoted(old) + ": " + e.what();
  }
  return {};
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
