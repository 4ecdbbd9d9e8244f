#include "covsim/app/clean.hpp"

#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <ostream>

#include "covsim/app/command_options.hpp"
#include "covsim/io/output_dir.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

constexpr const char* kDescription =
    "remove what killed runs left behind\n"
    "\n"
    "Looks in each DIR (default: output) and in the folders up to two levels below it (the\n"
    "layouts covsim writes: output/<scene>/<run>, <sweep>/<run>), and removes the leftovers\n"
    "of runs on this host whose process is gone (killed before they could save): hidden\n"
    "staging folders that carry covsim's staging marker, folders a dead commit moved aside\n"
    "(put back under their name when it is free) and stale locks. Folders of live runs and of\n"
    "other hosts are kept, and so is everything that is not covsim's: what looks like a\n"
    "leftover but is not is listed as skipped, with the reason. A run folder is not looked\n"
    "into, nor is anything deeper; name a deeper folder to clean there.\n";

constexpr const char* kFooter =
    "A file-system root, the home folder itself and /tmp itself are refused: name the\n"
    "folder of runs inside them.\n"
    "\n"
    "exit status: 0 done, 1 failed (an I/O error), 2 bad input";

// How deep below a named folder clean looks for runs and leftovers.
constexpr int kDepth = 2;

struct Totals {
  std::size_t removed = 0, restored = 0, incomplete = 0, skipped = 0;
};

void clean_below(const fs::path& dir, int depth, bool incomplete, bool dry_run, Totals& t,
                 std::ostream& out) {
  for (const LeftoverAction& a : stale_leftovers(dir, dry_run)) {
    out << describe(a, dry_run) << '\n';
    switch (a.kind) {
      case LeftoverAction::Kind::remove:
        ++t.removed;
        break;
      case LeftoverAction::Kind::restore:
        ++t.restored;
        break;
      case LeftoverAction::Kind::skip:
        ++t.skipped;
        break;
    }
  }
  std::error_code ec;
  std::vector<fs::path> folders;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_directory(ec) || e.is_symlink(ec)) continue;
    const std::string name = e.path().filename().string();
    if (!name.empty() && name[0] == '.') continue;  // leftovers (above) and hidden folders
    folders.push_back(e.path());
  }
  std::sort(folders.begin(), folders.end());
  const uid_t me = ::geteuid();
  for (const fs::path& f : folders) {
    if (const std::optional<RunMarker> m = read_run_marker(f)) {
      if (!incomplete || m->status == RunStatus::complete) continue;
      struct stat st {};
      if (::lstat(f.c_str(), &st) == 0 && st.st_uid != me) {
        out << (dry_run ? "would skip " : "skipped ") << f.string() << " (run "
            << to_string(m->status) << ", owned by another user)\n";
        ++t.skipped;
        continue;
      }
      const FolderCheck c = check_folder(f);
      if (c.state != FolderCheck::State::owned) {
        out << (dry_run ? "would skip " : "skipped ") << f.string() << " (run "
            << to_string(m->status) << ", not removed: " << c.reason << ")\n";
        ++t.skipped;
        continue;
      }
      std::string failed;
      if (!dry_run) {
        try {
          remove_owned_folder(f);
        } catch (const std::exception& e) {
          failed = e.what();
        }
      }
      if (failed.empty()) {
        out << (dry_run ? "would remove " : "removed ") << f.string() << " (run "
            << to_string(m->status) << ")\n";
        ++t.incomplete;
      } else {
        out << "skipped " << f.string() << " (run " << to_string(m->status)
            << ", cannot remove it: " << failed << ")\n";
        ++t.skipped;
      }
      continue;  // a run folder holds no further runs
    }
    if (is_run_folder(f)) continue;  // a marker covsim cannot read: never looked into
    if (depth > 0) clean_below(f, depth - 1, incomplete, dry_run, t, out);
  }
}

// A folder that holds far more than covsim's runs: cleaning it whole is a usage error.
std::string too_wide(const fs::path& d) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(d, ec), ec);
  if (c == c.root_path()) return "is the root of the file system";
  if (c == fs::path("/tmp")) return "is /tmp itself";
  std::vector<fs::path> homes;
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') homes.emplace_back(h);
  if (const passwd* pw = ::getpwuid(::geteuid()); pw != nullptr && pw->pw_dir != nullptr)
    homes.emplace_back(pw->pw_dir);
  for (const fs::path& h : homes) {
    if (c == fs::weakly_canonical(h, ec)) return "is the home folder itself";
  }
  return {};
}

struct CleanArgs {
  std::vector<std::string> dirs;
  bool incomplete = false, dry_run = false;
};

int clean(const CleanArgs& a, std::ostream& out, std::ostream& err) {
  std::vector<fs::path> dirs(a.dirs.begin(), a.dirs.end());
  const bool incomplete = a.incomplete, dry_run = a.dry_run;
  if (dirs.empty()) dirs.emplace_back("output");
  for (const fs::path& d : dirs) {
    std::error_code ec;
    if (!fs::is_directory(fs::symlink_status(d, ec)))
      throw UsageError("'" + d.string() + "' is not a folder");
    if (const std::string why = too_wide(d); !why.empty())
      throw UsageError("'" + d.string() + "' " + why +
                       ": clean looks for runs two levels deep, so name the folder of runs "
                       "(e.g. output) instead");
  }
  Totals t;
  for (const fs::path& d : dirs) clean_below(d, kDepth, incomplete, dry_run, t, out);
  err << "covsim clean: " << (dry_run ? "would remove " : "removed ") << t.removed << " leftover"
      << (t.removed == 1 ? "" : "s");
  if (t.restored > 0) err << ", " << (dry_run ? "would restore " : "restored ") << t.restored;
  if (incomplete)
    err << " and " << t.incomplete << " incomplete run" << (t.incomplete == 1 ? "" : "s");
  if (t.skipped > 0) err << "; skipped " << t.skipped << " (listed above, with the reason)";
  err << '\n';
  return 0;
}

}  // namespace

Subcommand add_clean_command(CLI::App& covsim) {
  CLI::App* app = covsim.add_subcommand("clean", kDescription);
  app->footer(kFooter);
  const auto a = std::make_shared<CleanArgs>();
  app->add_option("DIR", a->dirs, "folders to clean (default: output)");
  app->add_flag("--incomplete", a->incomplete,
                "also remove run folders marked interrupted or failed that hold\n"
                "exactly what their marker lists (one with anything else in it\n"
                "is skipped)");
  app->add_flag("--dry-run", a->dry_run,
                "list what would be done, in the same words; touch nothing");
  return {app, [a](std::ostream& out, std::ostream& err) { return clean(*a, out, err); }};
}

}  // namespace covsim
