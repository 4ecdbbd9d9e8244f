#include "covsim/io/sweep_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "covsim/io/yaml_fields.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

using yaml_fields::describe;
using yaml_fields::Field;
using yaml_fields::join_path;
using yaml_fields::Map;
using yaml_fields::Reporter;

constexpr std::uintmax_t kMaxSweepBytes = 1 << 20;

bool word_chars(const std::string& s, const char* extra) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [extra](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || std::strchr(extra, c) != nullptr;
  });
}

int line_of(const YAML::Node& n) {
  return n.IsDefined() && !n.Mark().is_null() ? n.Mark().line : -1;
}

std::string scalar_text(const Reporter& rep, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) rep.fail(n, path, "a value must be a single YAML scalar, got " + describe(n));
  return n.Scalar();
}

std::vector<std::string> read_range(const Reporter& rep, const Field& f) {
  const Map m(rep, f, {"from", "to", "step"});
  const Field from = m.field("from"), to = m.field("to"), step = m.field("step");
  if (!from.present() || !to.present())
    rep.fail(f.node, f.path, "a range needs 'from' and 'to' (integers; 'step' is optional)");
  const long long a = yaml_fields::read_integer(rep, from);
  const long long b = yaml_fields::read_integer(rep, to);
  // Counting down is asked for with a negative step: a from and to given the wrong way round
  // would otherwise run, in reverse, what was not meant.
  if (!step.present() && b < a)
    rep.fail(f.node, f.path,
             "the range from " + std::to_string(a) + " to " + std::to_string(b) +
                 " counts down; give a negative step (step: -1) to mean that, or swap from and to");
  const long long s = step.present() ? yaml_fields::read_integer(rep, step) : 1;
  if (s == 0) rep.fail(step.node, step.path, "the step of a range may not be 0");
  if (b != a && (b > a) != (s > 0))
    rep.fail(f.node, f.path,
             "the range from " + std::to_string(a) + " to " + std::to_string(b) + " by step " +
                 std::to_string(s) + " is empty");
  // In unsigned arithmetic: the span of two long longs may not fit in one.
  using U = unsigned long long;
  const U span =
      b >= a ? static_cast<U>(b) - static_cast<U>(a) : static_cast<U>(a) - static_cast<U>(b);
  const U stride = s > 0 ? static_cast<U>(s) : U{0} - static_cast<U>(s);
  const U steps = span / stride;
  if (steps >= kMaxSweepRuns)
    rep.fail(f.node, f.path,
             "the range has " + (steps == ~U{0} ? "2^64" : std::to_string(steps + 1)) +
                 " values, more than the " + std::to_string(kMaxSweepRuns) +
                 " runs a sweep may have");
  std::vector<std::string> values;
  for (U k = 0; k <= steps; ++k) {
    const U offset = k * stride;  // at most span: within [a, b]
    values.push_back(std::to_string(b >= a ? static_cast<long long>(static_cast<U>(a) + offset)
                                           : static_cast<long long>(static_cast<U>(a) - offset)));
  }
  return values;
}

std::vector<SweepAxis> read_axes(const Reporter& rep, const Field& f) {
  if (!f.present())
    rep.fail(f.where(), f.path,
             "missing: a sweep needs at least one axis (a scene key with a list of values)");
  if (!f.node.IsMap())
    rep.fail(f.node, f.path,
             "expected a map from scene keys to lists of values, got " + describe(f.node));
  std::vector<SweepAxis> axes;
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    if (!it->first.IsScalar()) rep.fail(it->first, f.path, "an axis is named by a scene key");
    const std::string key = it->first.Scalar();
    const std::string path = join_path(f.path, key);
    if (!word_chars(key, "._"))
      rep.fail(it->first, path,
               "'" + key +
                   "' is not a scene key path (letters, digits, '_' and '.', e.g. "
                   "avoidance.k_u or obstacles.0.radius)");
    if (std::any_of(axes.begin(), axes.end(), [&](const SweepAxis& a) { return a.key == key; }))
      rep.fail(it->first, path, "duplicate axis '" + key + "'");
    const YAML::Node v = it->second;
    SweepAxis axis{key, {}, line_of(it->first), {}};
    if (v.IsMap()) {
      axis.values = read_range(rep, {v, path, f.node});
      axis.value_lines.assign(axis.values.size(), line_of(v));
    } else if (v.IsSequence()) {
      if (v.size() == 0) rep.fail(v, path, "the axis has no values");
      if (v.size() > kMaxSweepRuns)
        rep.fail(v, path, "the axis has more than " + std::to_string(kMaxSweepRuns) + " values");
      for (std::size_t i = 0; i < v.size(); ++i) {
        axis.values.push_back(scalar_text(rep, v[i], path + "[" + std::to_string(i) + "]"));
        axis.value_lines.push_back(line_of(v[i]));
      }
      std::set<std::string> seen;
      for (const std::string& x : axis.values) {
        if (!seen.insert(x).second) rep.fail(v, path, "the value '" + x + "' is listed twice");
      }
    } else {
      rep.fail(v, path,
               "expected a list of values or a range {from, to, step}, got " + describe(v));
    }
    axes.push_back(std::move(axis));
  }
  if (axes.empty()) rep.fail(f.node, f.path, "a sweep needs at least one axis");
  return axes;
}

std::vector<Override> read_set(const Reporter& rep, const Field& f, std::vector<int>& lines) {
  std::vector<Override> set;
  if (!f.present() || f.node.IsNull()) return set;
  if (!f.node.IsMap())
    rep.fail(f.node, f.path, "expected a map from scene keys to values, got " + describe(f.node));
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    const std::string key = scalar_text(rep, it->first, f.path);
    const std::string path = join_path(f.path, key);
    if (!word_chars(key, "._")) rep.fail(it->first, path, "'" + key + "' is not a scene key path");
    if (std::any_of(set.begin(), set.end(), [&](const Override& o) { return o.path == key; }))
      rep.fail(it->first, path, "duplicate key '" + key + "'");
    set.push_back({key, scalar_text(rep, it->second, path)});
    lines.push_back(line_of(it->first));
  }
  return set;
}

SlurmResources read_slurm(const Reporter& rep, const Field& f) {
  SlurmResources r;
  const Map m(rep, f, {"time", "cpus_per_task", "mem", "partition", "sbatch", "setup"});
  if (const Field t = m.field("time"); t.present()) {
    r.time = yaml_fields::read_string(rep, t);
    static const std::regex kTime(
        R"(^(\d+|\d+:\d{2}|\d+:\d{2}:\d{2}|\d+-\d+|\d+-\d+:\d{2}|\d+-\d+:\d{2}:\d{2})$)");
    if (!std::regex_match(r.time, kTime) || r.time == "0")
      yaml_fields::check(rep, false, t,
                         "'" + r.time +
                             "' is not a Slurm time limit (minutes, MM:SS, HH:MM:SS, D-HH, "
                             "D-HH:MM or D-HH:MM:SS)");
  }
  if (const Field c = m.field("cpus_per_task"); c.present()) {
    const long long n = yaml_fields::read_integer(rep, c);
    yaml_fields::check(rep, n >= 1 && n <= 256, c, "must be an integer in [1, 256]");
    r.cpus_per_task = static_cast<int>(n);
  }
  if (const Field mem = m.field("mem"); mem.present()) {
    r.mem = yaml_fields::read_string(rep, mem);
    static const std::regex kMem(R"(^[1-9]\d{0,8}[KMGT]?$)");
    yaml_fields::check(rep, std::regex_match(r.mem, kMem), mem,
                       "'" + r.mem + "' is not a Slurm memory size (e.g. 2G, 512M)");
  }
  if (const Field p = m.field("partition"); p.present() && !p.node.IsNull()) {
    r.partition = yaml_fields::read_string(rep, p);
    yaml_fields::check(rep, word_chars(*r.partition, "_-."), p,
                       "'" + *r.partition + "' is not a partition name");
  }
  if (const Field s = m.field("sbatch"); s.present()) {
    const YAML::Node& list = yaml_fields::bounded_sequence(rep, s, 64);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = s.path + "[" + std::to_string(i) + "]";
      const std::string opt = scalar_text(rep, list[i], path);
      // One option per #SBATCH line: anything else would be read by the shell, not by Slurm.
      if (opt.rfind("--", 0) != 0 || opt.find_first_of("\n\r'\"`$;&|") != std::string::npos)
        rep.fail(list[i], path,
                 "'" + opt + "' is not one sbatch option (e.g. --qos=low, --account=proj)");
      r.sbatch.push_back(opt);
    }
  }
  if (const Field s = m.field("setup"); s.present()) {
    if (!s.node.IsSequence())
      rep.fail(s.node, s.path,
               "expected a list of shell lines (e.g. [module load gcc, source venv/bin/activate]), "
               "got " +
                   describe(s.node));
    const YAML::Node& list = yaml_fields::bounded_sequence(rep, s, 256);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = s.path + "[" + std::to_string(i) + "]";
      if (!list[i].IsScalar())
        rep.fail(list[i], path, "expected a shell line (a string), got " + describe(list[i]));
      const std::string line = list[i].Scalar();
      // Each entry is one line of the script: a line break would hide a second command in it.
      if (line.find_first_of("\n\r") != std::string::npos)
        rep.fail(list[i], path, "holds a line break: give each shell line as an entry of its own");
      r.setup.push_back(line);
    }
  }
  return r;
}

}  // namespace

SweepSpec load_sweep(const fs::path& file) {
  const std::string origin = file.string();
  const Reporter rep(origin);
  std::error_code ec;
  const auto st = fs::status(file, ec);
  if (st.type() == fs::file_type::not_found)
    rep.fail_line(-1, std::string("cannot open sweep file: ") + std::strerror(ENOENT));
  if (st.type() != fs::file_type::regular)
    rep.fail_line(-1, "cannot read sweep file: not a regular file");
  if (const std::uintmax_t size = fs::file_size(file, ec); !ec && size > kMaxSweepBytes)
    rep.fail_line(-1, "cannot read sweep file: more than " + std::to_string(kMaxSweepBytes) +
                          " bytes; a sweep file holds settings, not data");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof())
    rep.fail_line(-1, std::string("cannot read sweep file: ") + std::strerror(errno));
  yaml_fields::check_flow_nesting(rep, text.str());
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::ParserException& e) {
    yaml_fields::fail_parse(rep, e);
  }
  if (!root.IsMap())
    rep.fail_line(-1,
                  "a sweep file is a map with base, axes and optionally name, out, combine, "
                  "set and slurm; got " +
                      describe(root));
  try {
    const Field top{root, "", root};
    const Map m(rep, top, {"name", "base", "out", "combine", "set", "axes", "slurm"});
    SweepSpec s;
    s.file = file;
    s.name = file.stem().string();
    if (const Field n = m.field("name"); n.present()) {
      s.name = yaml_fields::read_string(rep, n);
      yaml_fields::check(rep, word_chars(s.name, "._-") && s.name[0] != '.', n,
                         "'" + s.name +
                             "' may not name a folder and a job: use letters, digits, '.', '_' "
                             "and '-'");
    }
    const Field base = m.field("base");
    if (!base.present()) rep.fail(root, "base", "missing: the scene file the sweep varies");
    const fs::path base_path(yaml_fields::read_string(rep, base));
    s.base = base_path.is_absolute() ? base_path : file.parent_path() / base_path;
    s.base_line = line_of(base.node);
    const std::string named = "'" + s.base.string() + "'";
    const fs::file_type type = fs::status(s.base, ec).type();
    if (type == fs::file_type::not_found) rep.fail(base.node, "base", "no scene file at " + named);
    if (type == fs::file_type::none)
      rep.fail(base.node, "base", "cannot look at " + named + ": " + ec.message());
    if (type == fs::file_type::directory)
      rep.fail(base.node, "base",
               named + " is a folder; base names the scene file the sweep varies");
    if (type != fs::file_type::regular)
      rep.fail(base.node, "base",
               named +
                   " is not a regular file (a device, pipe or socket); base names the scene "
                   "file the sweep varies");
    if (fs::equivalent(s.base, file, ec))
      rep.fail(base.node, "base",
               named + " is this sweep file itself; base names the scene file the sweep varies");
    if (const Field o = m.field("out"); o.present()) {
      s.out = fs::path(yaml_fields::read_string(rep, o));
      yaml_fields::check(rep, !s.out->empty(), o, "the folder name is empty");
    }
    if (const Field c = m.field("combine"); c.present())
      s.combine = yaml_fields::read_choice(rep, c, {"product", "zip"}) == 0 ? SweepCombine::product
                                                                            : SweepCombine::zip;
    s.set = read_set(rep, m.field("set"), s.set_lines);
    const Field axes = m.field("axes");
    s.axes_line = line_of(axes.present() ? axes.node : root);
    s.axes = read_axes(rep, axes);
    for (const SweepAxis& a : s.axes) {
      if (std::any_of(s.set.begin(), s.set.end(),
                      [&](const Override& o) { return o.path == a.key; }))
        rep.fail(axes.node, join_path("axes", a.key),
                 "'" + a.key + "' is both swept and fixed in set: keep one");
    }
    std::size_t runs = 1;
    if (s.combine == SweepCombine::zip) {
      runs = s.axes.front().values.size();
      for (const SweepAxis& a : s.axes) {
        if (a.values.size() != runs)
          rep.fail(axes.node, "axes",
                   "combine: zip needs axes of equal length, but " + s.axes.front().key + " has " +
                       std::to_string(runs) + " values and " + a.key + " has " +
                       std::to_string(a.values.size()));
      }
    } else {
      for (const SweepAxis& a : s.axes) {
        runs *= a.values.size();
        if (runs > kMaxSweepRuns)
          rep.fail(
              axes.node, "axes",
              "the product of the axes has more than " + std::to_string(kMaxSweepRuns) + " runs");
      }
    }
    s.slurm = read_slurm(rep, m.field("slurm"));
    return s;
  } catch (const YAML::Exception& e) {
    rep.fail_line(e.mark.is_null() ? -1 : e.mark.line, std::string("invalid sweep: ") + e.what());
  }
}

}  // namespace covsim
