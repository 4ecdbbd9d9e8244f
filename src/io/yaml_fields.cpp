#include "io/yaml_fields.hpp"

#include <charconv>
#include <cmath>

namespace covsim::yaml_fields {
/// Shortest decimal text that reads back to exactly v (locale independent).
std::string fmt(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

/// What a node is, for "expected X, got Y" messages.
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "no value";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      return (n.Tag() == "!" ? "the quoted string '" : "'") + n.Scalar() + "'";
    default:
      return "nothing";
  }
}

// ---- scalar readers ---------------------------------------------------------------------

void require_plain_scalar(const Reporter& rep, const Field& f, const char* what) {
  if (!f.node.IsScalar() || f.node.Tag() == "!")
    rep.fail(f.node, f.path, std::string("expected ") + what + ", got " + describe(f.node));
}

double read_number(const Reporter& rep, const Field& f) {
  require_plain_scalar(rep, f, "a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(f.node, v))
    rep.fail(f.node, f.path, "expected a number, got " + describe(f.node));
  if (!std::isfinite(v))
    rep.fail(f.node, f.path, "must be a finite number, got '" + f.node.Scalar() + "'");
  return v;
}

/// Strict decimal integer (yaml-cpp would read 010 as octal).
long long read_integer(const Reporter& rep, const Field& f) {
  require_plain_scalar(rep, f, "an integer");
  std::string s = f.node.Scalar();
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  long long v = 0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size())
    rep.fail(f.node, f.path, "expected an integer, got " + describe(f.node));
  return v;
}

bool read_bool(const Reporter& rep, const Field& f) {
  require_plain_scalar(rep, f, "true or false");
  bool v = false;
  if (!YAML::convert<bool>::decode(f.node, v))
    rep.fail(f.node, f.path, "expected true or false, got " + describe(f.node));
  return v;
}

std::string read_string(const Reporter& rep, const Field& f) {
  if (!f.node.IsScalar()) rep.fail(f.node, f.path, "expected a string, got " + describe(f.node));
  return f.node.Scalar();
}

/// One of `choices`; returns its index.
std::size_t read_choice(const Reporter& rep, const Field& f,
                        const std::vector<const char*>& choices) {
  const std::string s = read_string(rep, f);
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (s == choices[i]) return i;
    list += (i ? " | " : "") + std::string(choices[i]);
  }
  rep.fail(f.node, f.path, "must be one of " + list + ", got '" + s + "'");
}

void check(const Reporter& rep, bool ok, const Field& f, const std::string& reason) {
  if (!ok) rep.fail(f.where(), f.path, reason);
}

// ---- maps -------------------------------------------------------------------------------

/// A list of at most `max` entries.
const YAML::Node& bounded_sequence(const Reporter& rep, const Field& f, std::size_t max) {
  if (!f.node.IsSequence()) rep.fail(f.node, f.path, "expected a list, got " + describe(f.node));
  if (f.node.size() > max)
    rep.fail(f.node, f.path,
             "has " + std::to_string(f.node.size()) + " entries, more than the " +
                 std::to_string(max) + " allowed");
  return f.node;
}

/// A list of exactly n numbers, e.g. [x, y].
std::vector<double> read_tuple(const Reporter& rep, const Field& f, std::size_t n,
                               const char* shape) {
  if (!f.node.IsSequence() || f.node.size() != n)
    rep.fail(f.node, f.path,
             std::string("expected ") + shape + ", got " + describe(f.node) +
                 (f.node.IsSequence() ? " of " + std::to_string(f.node.size()) : ""));
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(read_number(rep, {f.node[i], join_path(f.path, std::to_string(i)), f.node}));
  return out;
}

}  // namespace covsim::yaml_fields
