#include "covsim/app/sweep.hpp"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "covsim/app/command_options.hpp"
#include "covsim/app/resources.hpp"
#include "covsim/app/sweep_emit.hpp"
#include "covsim/app/sweep_folder.hpp"
#include "covsim/app/sweep_plan.hpp"
#include "covsim/app/sweep_runner.hpp"
#include "covsim/io/output_dir.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

fs::path self_binary() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw std::runtime_error("cannot find the covsim binary (/proc/self/exe): " + ec.message());
  return p;
}

constexpr const char* kDescription =
    "many runs: locally, GNU parallel or Slurm\n"
    "\n"
    "Runs every run of a sweep file (a base scene, axes of scene keys with their values,\n"
    "combined as a product or zipped) into <out>/<key-value_key-value>/, one covsim run\n"
    "folder each, with a log in <out>/logs/. Every run is checked before any starts; a\n"
    "re-run skips the runs that are already complete.\n";

constexpr const char* kFooter =
    "--emit parallel FILE: run the list with  parallel --jobs N < FILE  (--sshlogin for other\n"
    "hosts); --emit slurm FILE: submit it with  sbatch FILE.\n"
    "\n"
    "exit status: 0 every run complete, 1 a run failed, 2 bad input,\n"
    "             130 / 143 interrupted by SIGINT / SIGTERM (the runs stop and save)";

struct SweepArgs {
  std::string file, out;
  std::vector<std::string> emit;  // ENGINE FILE
  int jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  int threads = 1;
  bool rerun = false, overwrite = false, dry_run = false, quiet = false;
  CLI::Option *out_option = nullptr, *jobs_option = nullptr;
};

void add_options(CLI::App& sweep, SweepArgs& a) {
  sweep.add_option("SWEEP", a.file, "the sweep file")->required();
  a.jobs_option = sweep
                      .add_option("--jobs", a.jobs,
                                  "run N runs at a time on this machine, 1 to 1024\n"
                                  "(default: the cores)")
                      ->type_name("N")
                      ->check(integer_in(1, 1024));
  sweep
      .add_option("--emit", a.emit,
                  "write the runs for another engine instead of running them:\n"
                  "ENGINE parallel (a GNU parallel job list) or slurm (an\n"
                  "sbatch job-array script)")
      ->type_name("ENGINE FILE")
      ->expected(2)
      ->multi_option_policy(CLI::MultiOptionPolicy::Throw);
  a.out_option = sweep
                     .add_option("--out", a.out,
                                 "the sweep's folder (default: the file's `out`, else\n"
                                 "output/sweeps/<name>)")
                     ->type_name("DIR")
                     ->check(folder_name());
  sweep
      .add_option("--threads", a.threads,
                  "threads within each run, 1 to 256 (default 1: see\n"
                  "docs/performance.md, Threads)")
      ->type_name("N")
      ->check(integer_in(1, 256));
  sweep.add_flag("--rerun", a.rerun, "run again the runs that are complete");
  sweep.add_flag("--overwrite", a.overwrite, "replace an existing --emit FILE");
  sweep.add_flag("--dry-run", a.dry_run, "check the sweep and list its runs; run nothing");
  sweep.add_flag("--quiet", a.quiet, "no progress line");
}

// Refuses an --emit FILE that is not a new or (with --overwrite) plain file; touches nothing.
void check_emit_file(const fs::path& file, bool overwrite) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(file, ec);
  // Only a plain file is ever replaced: a device, pipe or socket would be written through,
  // and a link would replace what it points to.
  if (st.type() == fs::file_type::directory)
    throw OutputRefused(quoted(file) + " is a folder; --emit writes a file");
  if (st.type() == fs::file_type::symlink)
    throw OutputRefused(quoted(file) +
                        " is a symbolic link; --emit replaces only a plain file: name the "
                        "file itself or a new one");
  if (st.type() != fs::file_type::not_found && st.type() != fs::file_type::regular)
    throw OutputRefused(quoted(file) +
                        " is a device, pipe or socket; --emit replaces only a plain file, even "
                        "with --overwrite: name a new file");
  if (st.type() != fs::file_type::not_found && !overwrite)
    throw OutputRefused(quoted(file) + " exists; pass --overwrite to replace it");
}

int sweep(const SweepArgs& a, std::ostream& out, std::ostream& err) {
  const bool emit = !a.emit.empty();
  const std::string engine = emit ? a.emit[0] : "";
  if (emit && engine != "parallel" && engine != "slurm")
    throw UsageError("option --emit: '" + engine + "' is not an engine (parallel or slurm)");
  if (emit && a.emit[1].empty())
    throw UsageError("option --emit " + engine + " needs the FILE to write");
  if (emit && a.jobs_option->count() > 0)
    throw UsageError("--jobs runs the sweep here; --emit writes it for another engine: pick one");
  if (a.overwrite && !emit)
    throw UsageError("--overwrite replaces an --emit FILE; to run complete runs again, --rerun");
  // The runs inherit the variable: the plan checks them against the limit they will get.
  const char* env = std::getenv(kMaxMemoryEnv);
  const MemoryLimit limit = memory_limit(env == nullptr ? "" : env, kMaxMemoryEnv);
  const fs::path emit_file = emit ? a.emit[1] : "";
  if (emit) check_emit_file(emit_file, a.overwrite);
  const SweepPlan plan = plan_sweep(
      a.file, a.out_option->count() > 0 ? std::optional<fs::path>(a.out) : std::nullopt, limit);
  if (a.dry_run) {
    check_sweep_folder(plan);
    const fs::path binary = self_binary();
    out << "sweep " << plan.spec.name << ": " << runs_word(plan.runs.size()) << " into "
        << plan.out.string() << '\n';
    for (const SweepRun& r : plan.runs)
      out << r.name << (run_is_complete(r) ? "  (complete)" : "") << "\n  "
          << shell_line(run_command(plan, r, binary, a.threads, a.rerun)) << '\n';
    return 0;
  }
  prepare_sweep_folder(plan);
  if (emit) {
    const fs::path binary = self_binary();
    const std::string text = engine == "parallel" ? parallel_job_list(plan, binary, a.rerun)
                                                  : slurm_script(plan, binary, a.rerun);
    write_file_atomic(emit_file, text);
    if (engine == "slurm") fs::permissions(emit_file, fs::perms::owner_exec, fs::perm_options::add);
    out << "covsim: sweep " << plan.spec.name << ": " << runs_word(plan.runs.size())
        << " written to " << emit_file.string()
        << "; run them with: " << (engine == "parallel" ? "parallel --jobs N < " : "sbatch ")
        << emit_file.string() << '\n';
    return 0;
  }
  return run_sweep_locally(plan, self_binary(), {a.jobs, a.threads, a.rerun, a.quiet}, out, err);
}

}  // namespace

Subcommand add_sweep_command(CLI::App& covsim) {
  CLI::App* app = covsim.add_subcommand("sweep", kDescription);
  app->footer(kFooter);
  const auto a = std::make_shared<SweepArgs>();
  add_options(*app, *a);
  return {app, [a](std::ostream& out, std::ostream& err) { return sweep(*a, out, err); }};
}

}  // namespace covsim
