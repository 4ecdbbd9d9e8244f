// Reading YAML scene fields with messages that name the file, line, field and reason. Private
// to src/io: the scene reader and the key table use it; yaml-cpp stays inside io.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "covsim/io/scene.hpp"

namespace covsim::yaml_fields {

/// Builds messages of the form `origin:line: path: reason`.
class Reporter {
 public:
  explicit Reporter(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& path,
                         const std::string& reason) const {
    std::ostringstream os;
    os << origin_;
    const bool marked = at.IsDefined() && !at.Mark().is_null();
    if (marked) os << ':' << at.Mark().line + 1;
    os << ": ";
    if (!path.empty()) os << path << ": ";
    os << reason;
    if (at.IsDefined() && !marked) os << " (set by an override)";
    throw SceneError(os.str());
  }
  [[noreturn]] void fail_line(int line0, const std::string& reason, int column0 = -1) const {
    std::ostringstream os;
    os << origin_;
    if (line0 >= 0) os << ':' << line0 + 1;
    if (line0 >= 0 && column0 >= 0) os << ':' << column0 + 1;
    os << ": " << reason;
    throw SceneError(os.str());
  }
  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

/// The most '[' and '{' one inside another that a scene or sweep file may have; either nests
/// a few.
inline constexpr int kMaxFlowNesting = 64;

/// Refuses text whose flow lists and maps nest deeper than kMaxFlowNesting, at the line and
/// column of the bracket that goes too deep. Run before yaml-cpp: its own guard (at 500 levels
/// of any kind) points at where its look-ahead stopped, the end of the line or the file.
void check_flow_nesting(const Reporter& rep, const std::string& text);

/// A yaml-cpp parse failure as `origin:line:column: reason`.
[[noreturn]] void fail_parse(const Reporter& rep, const YAML::ParserException& e);

/// Why yaml-cpp refused the text, without the place. Its depth guard says only "bad file",
/// which names neither the nesting nor the limit.
std::string parse_reason(const YAML::ParserException& e);

/// A located value: the node (possibly undefined) and its dotted path.
struct Field {
  YAML::Node node;
  std::string path;
  YAML::Node anchor;  ///< where to point when `node` is absent: the enclosing map

  bool present() const { return node.IsDefined(); }
  const YAML::Node& where() const { return present() ? node : anchor; }
};

/// Shortest decimal text that reads back to exactly v (locale independent).
std::string fmt(double v);

std::string join_path(const std::string& parent, const std::string& key);

/// What a node is, for "expected X, got Y" messages.
std::string describe(const YAML::Node& n);

void require_plain_scalar(const Reporter& rep, const Field& f, const char* what);

double read_number(const Reporter& rep, const Field& f);

/// Strict decimal integer (yaml-cpp would read 010 as octal).
long long read_integer(const Reporter& rep, const Field& f);

bool read_bool(const Reporter& rep, const Field& f);

std::string read_string(const Reporter& rep, const Field& f);

/// One of `choices`; returns its index.
std::size_t read_choice(const Reporter& rep, const Field& f,
                        const std::vector<const char*>& choices);

void check(const Reporter& rep, bool ok, const Field& f, const std::string& reason);

/// A list of at most `max` entries.
const YAML::Node& bounded_sequence(const Reporter& rep, const Field& f, std::size_t max);

/// A list of exactly n numbers, e.g. [x, y].
std::vector<double> read_tuple(const Reporter& rep, const Field& f, std::size_t n,
                               const char* shape);

/// A YAML map checked against a fixed set of allowed keys (unknown and duplicate keys are
/// errors). An absent optional section reads as empty.
class Map {
 public:
  Map(const Reporter& rep, const Field& f, std::vector<std::string> allowed)
      : path_(f.path), anchor_(f.where()) {
    if (!f.present()) return;
    if (!f.node.IsMap()) rep.fail(f.node, f.path, "expected a map, got " + describe(f.node));
    for (auto it = f.node.begin(); it != f.node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) rep.fail(key, f.path, "map keys must be plain names");
      const std::string name = key.Scalar();
      const std::string path = join_path(f.path, name);
      if (std::find_if(allowed.begin(), allowed.end(),
                       [&](const std::string& a) { return name == a; }) == allowed.end()) {
        std::string list;
        for (std::size_t i = 0; i < allowed.size(); ++i) list += (i ? ", " : "") + allowed[i];
        rep.fail(key, path, "unknown key '" + name + "' (allowed here: " + list + ")");
      }
      if (entries_.count(name)) rep.fail(key, path, "duplicate key '" + name + "'");
      entries_.emplace(name, it->second);
    }
  }

  Field field(const std::string& k) const {
    auto it = entries_.find(k);
    return {it == entries_.end() ? YAML::Node(YAML::NodeType::Undefined) : it->second,
            join_path(path_, k), anchor_};
  }

 private:
  std::string path_;
  YAML::Node anchor_;
  std::map<std::string, YAML::Node> entries_;
};

}  // namespace covsim::yaml_fields
