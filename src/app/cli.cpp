#include "app/cli.hpp"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <optional>
#include <ostream>

#include "app/clean.hpp"
#include "app/cli_args.hpp"
#include "app/interrupt.hpp"
#include "app/report.hpp"
#include "app/resources.hpp"
#include "app/run.hpp"
#include "app/sweep.hpp"
#include "io/output_dir.hpp"
#include "io/scene.hpp"
#include "io/scene_keys.hpp"

namespace covsim {

namespace {

constexpr const char* kCommands =
    "usage: covsim run SCENE [options]     run a scene (covsim run --help)\n"
    "       covsim sweep SWEEP [options]   many runs: locally, GNU parallel or Slurm\n"
    "       covsim report DIR... [--out D] merge the runs below DIR: tables, plots, report.md\n"
    "       covsim clean [DIR...]          remove what killed runs left behind\n"
    "       covsim defaults                print a scene file with every key at its default\n"
    "       covsim reference               print the scene key reference\n"
    "       covsim --version\n";

constexpr const char* kUsage =
    "usage: covsim run SCENE [options]\n"
    "\n"
    "Runs a scene file and writes its outputs (scene.yaml, timeseries.csv, global.csv,\n"
    "events.csv, summary.json, heatmaps, plots) into one folder, atomically.\n"
    "\n"
    "options:\n"
    "  --out DIR              output folder (default output/<scene name>/<seed>-<scene hash>);\n"
    "                         it must be new, empty, or an earlier covsim run with --overwrite\n"
    "  --overwrite            replace the earlier covsim run in --out DIR\n"
    "  --skip-complete        if --out DIR holds a complete run of this very scene, do\n"
    "                         nothing; replace an interrupted or failed one\n"
    "  --set key.path=value   override a scene field, e.g. --set coverage.k_u=0.2\n"
    "                         or --set obstacles.0.radius=2 (repeatable)\n"
    "  --duration T           simulated seconds (same as --set time.duration=T)\n"
    "  --seed N               random seed (same as --set seed=N)\n"
    "  --threads N            threads for the coverage passes (results do not change)\n"
    "  --no-render            no camera frames or videos, whatever the scene says\n"
    "  --device N             EGL device for rendering (also COVSIM_EGL_DEVICE)\n"
    "  --max-memory SIZE      refuse scenes that would need more (e.g. 4G; default half of\n"
    "                         physical memory, also COVSIM_MAX_MEMORY)\n"
    "  --quiet                no progress output\n"
    "  -h, --help             this text\n"
    "\n"
    "SIGINT (Ctrl-C) or SIGTERM stops the run after the current step and writes its outputs\n"
    "marked interrupted; a second signal stops at once (covsim clean removes the leftover).\n"
    "\n"
    "exit status: 0 done, 1 run failed (e.g. output not writable), 2 bad input,\n"
    "             130 / 143 interrupted by SIGINT / SIGTERM\n";

std::uint64_t memory_size(const std::string& what, const std::string& v) {
  const std::optional<std::uint64_t> bytes = parse_size(v);
  if (!bytes)
    throw UsageError(what + ": '" + v + "' is not a size (e.g. 4G, 512M or a number of bytes)");
  return *bytes;
}

}  // namespace

int cli_main(const std::vector<std::string>& raw_args, std::ostream& out, std::ostream& err) {
  try {
    if (raw_args.empty() || raw_args[0] == "-h" || raw_args[0] == "--help") {
      (raw_args.empty() ? err : out) << kCommands;
      return raw_args.empty() ? 2 : 0;
    }
    const std::vector<std::string> rest(raw_args.begin() + 1, raw_args.end());
    if (raw_args[0] == "sweep") return sweep_command(rest, out, err);
    if (raw_args[0] == "clean") return clean_command(rest, out, err);
    if (raw_args[0] == "report") return report_command(rest, out, err);
    const std::vector<std::string> args = split_equals(
        raw_args,
        {"--out", "--set", "--duration", "--seed", "--threads", "--device", "--max-memory"});
    if (args[0] == "--version") {
      out << "covsim " << COVSIM_VERSION << " (" << COVSIM_GIT_DESCRIBE << ")\n";
      return 0;
    }
    if (args[0] == "defaults" || args[0] == "reference") {
      if (args.size() > 1) throw UsageError("covsim " + args[0] + " takes no arguments");
      out << (args[0] == "defaults" ? default_scene_yaml() : scene_reference_markdown());
      return 0;
    }
    if (args[0] != "run")
      throw UsageError("unknown command '" + args[0] +
                       "' (commands: run, sweep, report, clean, defaults, reference)");
    std::optional<std::string> scene_path;
    std::vector<Override> overrides;
    RunOptions opt;
    std::uint64_t memory_limit = default_memory_limit();
    std::string limit_source = "half of physical memory";
    if (const char* env = std::getenv("COVSIM_MAX_MEMORY"); env != nullptr && *env != '\0') {
      memory_limit = memory_size("COVSIM_MAX_MEMORY", env);
      limit_source = "COVSIM_MAX_MEMORY";
    }
    for (std::size_t i = 1; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "-h" || a == "--help") {
        out << kUsage;
        return 0;
      } else if (a == "--out") {
        const std::string dir = need_value(args, i);
        if (dir.empty()) throw UsageError("option --out: the folder name is empty");
        opt.out_dir = dir;
      } else if (a == "--overwrite") {
        opt.overwrite = true;
      } else if (a == "--skip-complete") {
        opt.skip_complete = true;
      } else if (a == "--max-memory") {
        memory_limit = memory_size("option --max-memory", need_value(args, i));
        limit_source = "--max-memory";
      } else if (a == "--set") {
        overrides.push_back(parse_override(need_value(args, i)));
      } else if (a == "--duration") {
        overrides.push_back({"time.duration", need_value(args, i)});
      } else if (a == "--seed") {
        overrides.push_back({"seed", need_value(args, i)});
      } else if (a == "--threads") {
        opt.threads = parse_int(a, need_value(args, i), 1, 256);
      } else if (a == "--no-render") {
        opt.render = false;
      } else if (a == "--device") {
        opt.device = parse_int(a, need_value(args, i), 0, 1024);
      } else if (a == "--quiet") {
        opt.quiet = true;
      } else if (!a.empty() && a[0] == '-') {
        throw UsageError("unknown option '" + a + "'");
      } else if (!scene_path) {
        scene_path = a;
      } else {
        throw UsageError("more than one scene given ('" + *scene_path + "' and '" + a + "')");
      }
    }
    if (!scene_path) throw UsageError("no scene file given");
    // Caught from before the scene loads, so that a signal during set-up also ends in a
    // folder marked interrupted rather than in nothing.
    InterruptGuard guard;
    const Scene scene = load_scene(*scene_path, overrides);
    opt.memory = MemoryLimit{memory_limit, limit_source};
    opt.command_line.push_back("covsim");
    opt.command_line.insert(opt.command_line.end(), raw_args.begin(), raw_args.end());
    opt.overrides = overrides;
    const RunOutcome done = run_scene(scene, opt);
    return done.status == RunStatus::interrupted ? 128 + done.signal : 0;
  } catch (const UsageError& e) {
    const std::string cmd = raw_args.empty() ? "run" : raw_args[0];
    const bool known = cmd == "sweep" || cmd == "clean";
    err << "covsim: " << e.what() << "\ncovsim: see 'covsim " << (known ? cmd : "run")
        << " --help'\n";
    return 2;
  } catch (const SceneError& e) {
    err << "covsim: " << e.what() << '\n';
    return 2;
  } catch (const OutputRefused& e) {
    err << "covsim: refusing the output folder: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    err << "covsim: error: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace covsim
