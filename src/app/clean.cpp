#include "app/clean.hpp"

#include <filesystem>
#include <ostream>

#include "app/cli_args.hpp"
#include "io/output_dir.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

constexpr const char* kUsage =
    "usage: covsim clean [DIR...] [options]\n"
    "\n"
    "Removes, below each DIR (default: output), the hidden staging folders of runs on this\n"
    "host whose process is gone (killed before they could save). Folders of live runs and of\n"
    "other hosts are kept, and so is everything that is not covsim's.\n"
    "\n"
    "options:\n"
    "  --incomplete   also remove run folders marked interrupted or failed\n"
    "  --dry-run      list what would be removed; remove nothing\n"
    "  -h, --help     this text\n";

struct Totals {
  std::size_t staging = 0, incomplete = 0;
};

void clean_below(const fs::path& dir, bool incomplete, bool dry_run, Totals& t, std::ostream& out) {
  for (const fs::path& p : remove_stale_staging(dir, dry_run)) {
    out << (dry_run ? "would remove " : "removed ") << p.string()
        << " (staging folder of a dead run)\n";
    ++t.staging;
  }
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_directory(ec) || e.is_symlink(ec)) continue;
    const std::string name = e.path().filename().string();
    if (!name.empty() && name[0] == '.') continue;  // staging folders of live runs
    if (const std::optional<RunMarker> m = read_run_marker(e.path())) {
      if (incomplete && m->status != RunStatus::complete) {
        out << (dry_run ? "would remove " : "removed ") << e.path().string() << " (run "
            << to_string(m->status) << ")\n";
        if (!dry_run) fs::remove_all(e.path(), ec);
        ++t.incomplete;
      }
      continue;  // a run folder holds no further runs
    }
    clean_below(e.path(), incomplete, dry_run, t, out);
  }
}

}  // namespace

int clean_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<fs::path> dirs;
  bool incomplete = false, dry_run = false;
  for (const std::string& a : args) {
    if (a == "-h" || a == "--help") {
      out << kUsage;
      return 0;
    } else if (a == "--incomplete") {
      incomplete = true;
    } else if (a == "--dry-run") {
      dry_run = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else {
      dirs.emplace_back(a);
    }
  }
  if (dirs.empty()) dirs.emplace_back("output");
  for (const fs::path& d : dirs) {
    std::error_code ec;
    if (!fs::is_directory(fs::symlink_status(d, ec)))
      throw UsageError("'" + d.string() + "' is not a folder");
  }
  Totals t;
  for (const fs::path& d : dirs) clean_below(d, incomplete, dry_run, t, out);
  err << "covsim clean: " << (dry_run ? "would remove " : "removed ") << t.staging
      << " staging folder" << (t.staging == 1 ? "" : "s");
  if (incomplete)
    err << " and " << t.incomplete << " incomplete run" << (t.incomplete == 1 ? "" : "s");
  err << '\n';
  return 0;
}

}  // namespace covsim
