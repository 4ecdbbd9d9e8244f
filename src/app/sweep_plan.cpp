#include "covsim/app/sweep_plan.hpp"

#include <cctype>
#include <map>
#include <set>
#include <utility>

#include "covsim/app/scene_check.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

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
  // A sweep's runs are merged by its report, not watched one by one: each page and its
  // keyframes (about 5 MB a paper-scene run) are written only where the sweep asks for them.
  bool replay_named = false;
  for (const Override& o : s.set) replay_named |= o.path == "outputs.replay";
  for (const SweepAxis& a : s.axes) replay_named |= a.key == "outputs.replay";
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
    // After the axes' values, which runs.csv reads by their place in the list.
    if (!replay_named) run.overrides.push_back({"outputs.replay", "false"});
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

std::string runs_word(std::size_t n) { return std::to_string(n) + (n == 1 ? " run" : " runs"); }

}  // namespace covsim
