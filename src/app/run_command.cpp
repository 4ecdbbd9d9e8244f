#include "covsim/app/run_command.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <ostream>

#include "covsim/app/command_options.hpp"
#include "covsim/app/interrupt.hpp"
#include "covsim/app/resources.hpp"
#include "covsim/app/run.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {
namespace {

constexpr const char* kDescription =
    "run a scene\n"
    "\n"
    "Runs a scene file and writes its outputs (scene.yaml, timeseries.csv, global.csv,\n"
    "events.csv, summary.json, heatmaps, plots) into one folder, atomically.\n";

constexpr const char* kFooter =
    "SIGINT (Ctrl-C) or SIGTERM stops the run after the current step and writes its outputs\n"
    "marked interrupted; a second signal stops at once (covsim clean removes the leftover).\n"
    "\n"
    "exit status: 0 done, 1 run failed (e.g. output not writable), 2 bad input,\n"
    "             130 / 143 interrupted by SIGINT / SIGTERM";

// What the options hold once parsed, and the options whose order or presence matters.
struct RunArgs {
  std::string scene, out, max_memory;
  bool overwrite = false, skip_complete = false, no_render = false, quiet = false;
  int threads = 1, device = 0;
  CLI::Option *out_option = nullptr, *set = nullptr, *duration = nullptr, *seed = nullptr;
  CLI::Option *device_option = nullptr, *max_memory_option = nullptr;
};

void add_options(CLI::App& run, RunArgs& a) {
  run.add_option("SCENE", a.scene, "the scene file (covsim defaults prints one)")->required();
  a.out_option = run.add_option("--out", a.out,
                                "output folder (default output/<scene name>/<seed>-<scene hash>);\n"
                                "it must be new, empty, or an earlier covsim run with --overwrite")
                     ->type_name("DIR")
                     ->check(folder_name());
  run.add_flag("--overwrite", a.overwrite, "replace the earlier covsim run in --out DIR");
  run.add_flag("--skip-complete", a.skip_complete,
               "if --out DIR holds a complete run of this very scene, do\n"
               "nothing; replace an interrupted or failed one");
  a.set = run.add_option("--set",
                         "override a scene field, e.g. --set coverage.k_u=0.2\n"
                         "or --set obstacles.0.radius=2 (repeatable)")
              ->type_name("KEY=VALUE");
  a.duration = run.add_option("--duration", "simulated seconds (same as --set time.duration=T)")
                   ->type_name("T");
  a.seed = run.add_option("--seed", "random seed (same as --set seed=N)")->type_name("N");
  run.add_option("--threads", a.threads,
                 "threads for the coverage passes, 1 to 256 (default 1; results\n"
                 "do not change)")
      ->type_name("N")
      ->check(integer_in(1, 256));
  run.add_flag("--no-render", a.no_render, "no camera frames or videos, whatever the scene says");
  a.device_option =
      run.add_option("--device", a.device,
                     "EGL device for rendering, 0 to 1024 (default COVSIM_EGL_DEVICE,\n"
                     "else the first GPU, else the software one)")
          ->type_name("N")
          ->check(integer_in(0, 1024));
  a.max_memory_option = run.add_option("--max-memory", a.max_memory,
                                       "refuse scenes that would need more (e.g. 4G; default\n"
                                       "half of physical memory)")
                            ->type_name("SIZE")
                            ->envname(kMaxMemoryEnv);
  run.add_flag("--quiet", a.quiet, "no progress output");
}

// --set, --duration and --seed in the order given, so that a later one wins as it reads.
std::vector<Override> overrides(const CLI::App& run, const RunArgs& a) {
  std::vector<Override> o;
  std::map<const CLI::Option*, std::size_t> used;
  for (const CLI::Option* opt : run.parse_order()) {
    if (opt != a.set && opt != a.duration && opt != a.seed) continue;
    const std::string& v = opt->results().at(used[opt]++);
    if (opt == a.set)
      o.push_back(parse_override(v));
    else
      o.push_back({opt == a.duration ? "time.duration" : "seed", v});
  }
  return o;
}

bool given(const CLI::App& run, const CLI::Option* opt) {
  const std::vector<CLI::Option*>& order = run.parse_order();
  return std::find(order.begin(), order.end(), opt) != order.end();
}

int run(const CLI::App& app, const RunArgs& a, const std::vector<std::string>& args) {
  // The environment's value is CLI11's too, but not on the command line.
  const MemoryLimit limit =
      memory_limit(a.max_memory, given(app, a.max_memory_option) ? "--max-memory" : kMaxMemoryEnv);
  RunOptions opt;
  if (a.out_option->count() > 0) opt.out_dir = a.out;
  opt.overwrite = a.overwrite;
  opt.skip_complete = a.skip_complete;
  opt.threads = a.threads;
  opt.render = !a.no_render;
  if (a.device_option->count() > 0) opt.device = a.device;
  opt.quiet = a.quiet;
  opt.overrides = overrides(app, a);
  opt.command_line.push_back("covsim");
  opt.command_line.insert(opt.command_line.end(), args.begin(), args.end());
  // Caught from before the scene loads, so that a signal during set-up also ends in a
  // folder marked interrupted rather than in nothing.
  InterruptGuard guard;
  const Scene scene = load_scene(a.scene, opt.overrides);
  opt.memory = limit;
  const RunOutcome done = run_scene(scene, opt);
  return done.status == RunStatus::interrupted ? 128 + done.signal : 0;
}

}  // namespace

Subcommand add_run_command(CLI::App& covsim, const std::vector<std::string>& args) {
  CLI::App* app = covsim.add_subcommand("run", kDescription);
  app->footer(kFooter);
  const auto a = std::make_shared<RunArgs>();
  add_options(*app, *a);
  return {app, [app, a, args](std::ostream&, std::ostream&) { return run(*app, *a, args); }};
}

}  // namespace covsim
