#include "app/sweep.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "app/command_options.hpp"
#include "app/interrupt.hpp"
#include "app/resources.hpp"
#include "app/scene_check.hpp"
#include "io/output_dir.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

constexpr const char* kSweepMarker = ".covsim-sweep";

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string runs_word(std::size_t n) { return std::to_string(n) + (n == 1 ? " run" : " runs"); }

// Quoted only when the shell would split or expand it, so the job lists stay readable.
std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
           std::strchr("/._-+=:,@%", c) != nullptr;
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

// A value as a file-name word: anything but letters, digits, '.', '+' and '-' becomes '_'.
std::string name_word(const std::string& s) {
  std::string w;
  for (char c : s) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '+' ||
                      c == '-' || c == '_';
    w += keep ? c : '_';
  }
  return w.empty() ? "_" : w;
}

fs::path self_binary() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
    throw std::runtime_error("cannot find the covsim binary (/proc/self/exe): " + ec.message());
  return p;
}

// Each run's axis values: the product (first axis slowest) or the zip of the axes.
std::vector<std::vector<std::size_t>> points(const SweepSpec& s) {
  std::vector<std::vector<std::size_t>> out;
  if (s.combine == SweepCombine::zip) {
    for (std::size_t k = 0; k < s.axes.front().values.size(); ++k)
      out.emplace_back(s.axes.size(), k);
    return out;
  }
  std::vector<std::size_t> idx(s.axes.size(), 0);
  while (true) {
    out.push_back(idx);
    std::size_t a = s.axes.size();
    while (a > 0) {
      --a;
      if (++idx[a] < s.axes[a].values.size()) break;
      idx[a] = 0;
      if (a == 0) return out;
    }
  }
}

}  // namespace

SweepPlan plan_sweep(const fs::path& file, const std::optional<fs::path>& out,
                     const std::optional<MemoryLimit>& limit) {
  SweepPlan plan;
  plan.spec = load_sweep(file);
  const SweepSpec& s = plan.spec;
  const fs::path base = fs::absolute(s.base).lexically_normal();
  plan.out = fs::absolute(out     ? *out
                          : s.out ? *s.out
                                  : fs::path("output/sweeps") / s.name)
                 .lexically_normal();
  const std::string origin = file.string();
  // `file:line: ` for a place in the sweep file (0-based line, -1 unknown).
  const auto at = [&origin](int line) {
    return origin + (line >= 0 ? ":" + std::to_string(line + 1) : std::string()) + ": ";
  };
  const auto line_in = [](const std::vector<int>& lines, std::size_t i) {
    return i < lines.size() ? lines[i] : -1;
  };
  const auto refuses = [&base](const std::vector<Override>& o) -> std::optional<std::string> {
    try {
      (void)load_scene(base.string(), o);
      return std::nullopt;
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
  };
  if (const std::optional<std::string> all = refuses(s.set)) {
    const auto base_rejected = [&](const std::string& why) {
      return SceneError(at(s.base_line) + "base: the scene " + quoted(base) +
                        " is rejected: " + why);
    };
    if (s.set.empty()) throw base_rejected(*all);
    if (const std::optional<std::string> alone = refuses({})) throw base_rejected(*alone);
    // `set` entry by entry: the first that the scene refuses is named with its line.
    std::size_t n = 1;
    std::optional<std::string> why;
    while (n < s.set.size() &&
           !(why = refuses(std::vector<Override>(s.set.begin(), s.set.begin() + n))))
      ++n;
    const Override& o = s.set[n - 1];
    throw SceneError(at(line_in(s.set_lines, n - 1)) + "set." + o.path + ": the value '" + o.value +
                     "' is rejected by the base scene: " + why.value_or(*all));
  }
  // Each value alone next, so that a rejected value is named with its axis.
  for (const SweepAxis& a : s.axes) {
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      std::vector<Override> o = s.set;
      o.push_back({a.key, a.values[i]});
      if (const std::optional<std::string> why = refuses(o))
        throw SceneError(at(line_in(a.value_lines, i)) + "axes." + a.key + ": the value '" +
                         a.values[i] + "' is rejected by the base scene: " + *why);
    }
  }
  const MemoryLimit run_limit = limit ? *limit : memory_limit("", kMaxMemoryEnv);
  std::set<std::string> names;
  std::map<std::string, std::string> by_hash;  // scene hash -> the run's point
  for (const std::vector<std::size_t>& p : points(s)) {
    SweepRun run;
    run.overrides = s.set;
    std::string point;
    for (std::size_t a = 0; a < s.axes.size(); ++a) {
      const std::string& v = s.axes[a].values[p[a]];
      run.overrides.push_back({s.axes[a].key, v});
      run.name += (a ? "_" : "") + name_word(s.axes[a].key) + "-" + name_word(v);
      point += (a ? ", " : "") + s.axes[a].key + " = " + v;
    }
    if (!names.insert(run.name).second)
      throw SceneError(at(s.axes_line) + "axes: two runs would share the folder name '" + run.name +
                       "' (values that differ only in characters other than letters, digits, "
                       "'.', '+', '-' and '_'); make the values distinct in those");
    try {
      const Scene scene = load_scene(base.string(), run.overrides);
      // Every check a run makes before it starts, so that no run of the sweep fails on one.
      validate(scene, {true, run_limit});
      run.scene_hash = scene_hash(scene);
    } catch (const SceneError& e) {
      throw SceneError(at(s.axes_line) + "axes: the run " + point +
                       " is rejected by the base scene: " + e.what());
    }
    if (const auto [seen, fresh] = by_hash.emplace(run.scene_hash, point); !fresh)
      throw SceneError(at(s.axes_line) + "axes: the runs " + seen->second + " and " + point +
                       " are the same scene (hash " + run.scene_hash +
                       "): the values differ only in how they are written; list each once");
    run.folder = plan.out / run.name;
    plan.runs.push_back(std::move(run));
  }
  plan.spec.base = base;
  return plan;
}

std::vector<std::string> run_command(const SweepPlan& plan, const SweepRun& run,
                                     const fs::path& covsim_binary, int threads, bool overwrite) {
  std::vector<std::string> argv{covsim_binary.string(), "run", plan.spec.base.string()};
  for (const Override& o : run.overrides) {
    argv.push_back("--set");
    argv.push_back(o.path + "=" + o.value);
  }
  argv.insert(argv.end(), {"--out", run.folder.string(), "--threads", std::to_string(threads),
                           "--quiet", overwrite ? "--overwrite" : "--skip-complete"});
  return argv;
}

namespace {

std::string shell_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + shell_quote(a);
  return line;
}

fs::path log_of(const SweepPlan& plan, const SweepRun& run) {
  return plan.out / "logs" / (run.name + ".log");
}

// Each attempt at a run appends to its log: an emitted job that is submitted again would
// otherwise empty the log of a complete run before covsim run finds it complete and skips it.
std::string log_redirect(const SweepPlan& plan, const SweepRun& run) {
  return " >> " + shell_quote(log_of(plan, run).string()) + " 2>&1";
}

}  // namespace

std::string parallel_job_list(const SweepPlan& plan, const fs::path& covsim_binary,
                              bool overwrite) {
  std::string text;
  for (const SweepRun& r : plan.runs) {
    text += shell_line(run_command(plan, r, covsim_binary, 1, overwrite)) + log_redirect(plan, r) +
            "\n";
  }
  return text;
}

std::string slurm_script(const SweepPlan& plan, const fs::path& covsim_binary, bool overwrite) {
  const SlurmResources& res = plan.spec.slurm;
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "#SBATCH --job-name=" << plan.spec.name << '\n'
    << "#SBATCH --array=0-" << plan.runs.size() - 1 << '\n'
    << "#SBATCH --time=" << res.time << '\n'
    << "#SBATCH --cpus-per-task=" << res.cpus_per_task << '\n'
    << "#SBATCH --mem=" << res.mem << '\n';
  if (res.partition) s << "#SBATCH --partition=" << *res.partition << '\n';
  for (const std::string& o : res.sbatch) s << "#SBATCH " << o << '\n';
  // sbatch splits its lines at blanks but reads double quotes, and expands '%' patterns: a
  // folder may have spaces and '%', not quotes or line breaks.
  const std::string folder = (plan.out / "slurm").string();
  if (folder.find_first_of("\"\\\n\r") != std::string::npos)
    throw OutputRefused("the sweep folder " + quoted(plan.out) +
                        " has a quote, backslash or line break, which an #SBATCH line cannot "
                        "carry; name another folder with --out");
  std::string log;
  for (char c : folder) log += c == '%' ? std::string("%%") : std::string(1, c);
  log += "/%A_%a.out";
  if (log.find_first_of(" \t") != std::string::npos) log = "\"" + log + "\"";
  s << "#SBATCH --output=" << log << '\n'
    << "# Written by covsim sweep from " << fs::absolute(plan.spec.file).string() << ": "
    << runs_word(plan.runs.size()) << ", one array task each.\n"
    << "# At the time limit Slurm sends SIGTERM: the run stops after its current step and\n"
    << "# writes its folder marked interrupted (exit 143). Submitting again skips the runs that\n"
    << "# are complete.\n";
  if (res.setup.empty()) {
    s << "set -eu\n";
  } else {
    // Unset variables are an error only after the set-up: module and virtualenv scripts
    // read some, and a failing set-up line still stops the task.
    s << "set -e\n"
      << "# slurm.setup of the sweep file:\n";
    for (const std::string& line : res.setup) s << line << '\n';
    s << "set -u\n";
  }
  s << "case \"${SLURM_ARRAY_TASK_ID:?not a Slurm array task}\" in\n";
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const SweepRun& r = plan.runs[i];
    s << "  " << i << ") exec "
      << shell_line(run_command(plan, r, covsim_binary, res.cpus_per_task, overwrite))
      << log_redirect(plan, r) << " ;;\n";
  }
  s << "  *) echo \"no run for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\n"
    << "esac\n";
  return s.str();
}

namespace {

// The sweep's folder: new, empty, or one this sweep wrote before. Holds the sweep file as it
// was, the run list, the logs and the Slurm output.
// Refuses (OutputRefused) a sweep folder that is not new, empty or this sweep's; touches nothing.
void check_folder_free(const SweepPlan& plan) {
  const fs::path& out = plan.out;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (st.type() != fs::file_type::not_found) {
    if (st.type() != fs::file_type::directory)
      throw OutputRefused(quoted(out) + " is not a folder");
    const fs::path marker = out / kSweepMarker;
    if (fs::is_regular_file(fs::symlink_status(marker, ec))) {
      std::ifstream in(marker);
      std::string first, name;
      std::getline(in, first);
      std::getline(in, name);
      if (name != "name: " + plan.spec.name)
        throw OutputRefused(quoted(out) + " holds another sweep (" + name +
                            "); name another folder with --out");
    } else if (!fs::is_empty(out, ec)) {
      throw OutputRefused(quoted(out) +
                          " is a folder that is not a covsim sweep (it has no .covsim-sweep "
                          "marker): name a new or empty folder with --out");
    }
  }
}

void prepare_folder(const SweepPlan& plan) {
  check_folder_free(plan);
  const fs::path& out = plan.out;
  std::error_code ec;
  fs::create_directories(out / "logs", ec);
  if (!ec) fs::create_directories(out / "slurm", ec);
  if (ec)
    throw std::runtime_error("cannot create the sweep folder " + quoted(out) + ": " + ec.message());
  write_file_atomic(out / kSweepMarker, "covsim sweep\nname: " + plan.spec.name + "\n");
  std::ifstream in(plan.spec.file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  write_file_atomic(out / "sweep.yaml", text.str());
  std::string csv = "run,folder,scene_hash";
  for (const SweepAxis& a : plan.spec.axes) csv += "," + a.key;
  csv += "\n";
  for (const SweepRun& r : plan.runs) {
    csv += r.name + "," + r.folder.string() + "," + r.scene_hash;
    for (std::size_t a = 0; a < plan.spec.axes.size(); ++a)
      csv += "," + r.overrides[plan.spec.set.size() + a].value;
    csv += "\n";
  }
  write_file_atomic(out / "runs.csv", csv);
}

bool complete_already(const SweepRun& r) {
  const std::optional<RunMarker> m = read_run_marker(r.folder);
  return m && m->status == RunStatus::complete && m->scene_hash == r.scene_hash;
}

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

int run_local(const SweepPlan& plan, int jobs, int threads, bool rerun, bool quiet,
              std::ostream& out, std::ostream& err) {
  const fs::path binary = self_binary();
  std::vector<std::size_t> queue;
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (!rerun && complete_already(plan.runs[i]))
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
  SweepProgress progress(err, quiet, plan.spec.name, plan.runs.size());
  progress.show(done, skipped, failed.size(), running.size(), true);
  while ((!queue.empty() && interrupt_signal() == 0) || !running.empty()) {
    // Each signal the sweep gets, every run gets once: the first stops them after their
    // step (they save, marked interrupted), a second at once.
    while (forwarded < interrupt_count()) {
      ++forwarded;
      for (const Child& c : running) ::kill(c.pid, interrupt_signal());
    }
    while (interrupt_signal() == 0 && !queue.empty() && static_cast<int>(running.size()) < jobs) {
      const std::size_t i = queue.back();
      queue.pop_back();
      running.push_back({spawn(run_command(plan, plan.runs[i], binary, threads, rerun),
                               log_of(plan, plan.runs[i])),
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
      if (!quiet) {
        err << (::isatty(STDERR_FILENO) ? "\r\033[K" : "") << "covsim sweep: run "
            << plan.runs[i].name << " failed (exit " << code
            << "); its log: " << log_of(plan, plan.runs[i]).string() << '\n';
      }
    }
  }
  progress.show(done, skipped, failed.size(), 0, true);
  out << "covsim: sweep " << plan.spec.name << ": " << runs_word(plan.runs.size()) << ": "
      << complete + skipped << " complete (" << skipped << " skipped as complete before), "
      << failed.size() << " failed, " << interrupted.size() << " interrupted, " << queue.size()
      << " not started; folders in " << plan.out.string() << '\n';
  for (std::size_t i : failed)
    out << "  failed: " << plan.runs[i].name << " (log " << log_of(plan, plan.runs[i]).string()
        << ")\n";
  if (interrupt_signal() != 0) return 128 + interrupt_signal();
  return failed.empty() && interrupted.empty() ? 0 : 1;
}

}  // namespace

namespace {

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
    check_folder_free(plan);
    const fs::path binary = self_binary();
    out << "sweep " << plan.spec.name << ": " << runs_word(plan.runs.size()) << " into "
        << plan.out.string() << '\n';
    for (const SweepRun& r : plan.runs)
      out << r.name << (complete_already(r) ? "  (complete)" : "") << "\n  "
          << shell_line(run_command(plan, r, binary, a.threads, a.rerun)) << '\n';
    return 0;
  }
  prepare_folder(plan);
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
  return run_local(plan, a.jobs, a.threads, a.rerun, a.quiet, out, err);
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
