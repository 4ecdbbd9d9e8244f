#include "covsim/io/yaml_fields.hpp"

#include <yaml-cpp/depthguard.h>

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

// ---- nesting ----------------------------------------------------------------------------

namespace {

int indentation(const std::string& text, std::size_t line_start) {
  std::size_t i = line_start;
  while (i < text.size() && text[i] == ' ') ++i;
  return static_cast<int>(i - line_start);
}

}  // namespace

// A scan of YAML's lexical structure, enough to tell a flow bracket from one in a quoted or
// plain scalar, a comment or a block scalar. It need not be exact: it only has to find nesting
// that no scene or sweep file has, without refusing what one holds.
void check_flow_nesting(const Reporter& rep, const std::string& text) {
  int depth = 0;
  int line = 0;
  std::size_t line_start = 0;
  bool token_start = true;  // a new token, so a bracket or a quote opens one
  bool after_space = true;  // so that '#' opens a comment
  const auto next_is_blank = [&](std::size_t i) {
    return i + 1 >= text.size() || text[i + 1] == ' ' || text[i + 1] == '\t' ||
           text[i + 1] == '\n' || text[i + 1] == '\r';
  };
  const auto new_line = [&](std::size_t i) {
    ++line;
    line_start = i + 1;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      new_line(i);
      token_start = true;
      after_space = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      after_space = true;
      continue;
    }
    if (c == '#' && after_space) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    const bool was_start = token_start;
    after_space = false;
    token_start = false;
    if (was_start && (c == '"' || c == '\'')) {
      for (++i; i < text.size(); ++i) {
        if (text[i] == '\n') new_line(i);
        if (c == '"' && text[i] == '\\' && i + 1 < text.size()) {
          if (text[i + 1] == '\n') new_line(i + 1);
          ++i;
        } else if (text[i] == c) {
          if (c == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
            ++i;  // '' is a quote inside single quotes
          } else {
            break;
          }
        }
      }
      continue;
    }
    if (depth == 0 && was_start && (c == '|' || c == '>')) {
      // A block scalar: its lines, indented deeper than the line that opens it, are text.
      const int parent = indentation(text, line_start);
      while (i < text.size() && text[i] != '\n') ++i;
      while (i < text.size()) {
        const std::size_t start = i + 1;
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const bool blank = text.find_first_not_of(" \t\r", start) >= end;
        if (start >= text.size() || (!blank && indentation(text, start) <= parent)) break;
        new_line(i);
        i = end;
      }
      if (i < text.size()) new_line(i);
      token_start = true;
      after_space = true;
      continue;
    }
    if ((c == '[' || c == '{') && (depth > 0 || was_start)) {
      if (++depth > kMaxFlowNesting)
        rep.fail_line(line,
                      "lists and maps ('[' and '{') nested deeper than " +
                          std::to_string(kMaxFlowNesting) +
                          " levels; scene and sweep files nest a few",
                      static_cast<int>(i - line_start));
      token_start = true;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    } else if (c == ',' && depth > 0) {
      token_start = true;
    } else if (c == ':' || c == '-' || c == '?') {
      token_start = depth > 0 || next_is_blank(i);
    } else if (was_start && (c == '&' || c == '!')) {
      // An anchor or a tag comes before its node, which may be a flow collection.
      while (i + 1 < text.size() && !next_is_blank(i) && text[i + 1] != '[' && text[i + 1] != '{')
        ++i;
      token_start = true;
    }
  }
}

// ---- parse failures ---------------------------------------------------------------------

std::string parse_reason(const YAML::ParserException& e) {
  // yaml-cpp stops recursing at a fixed depth, with no text of its own for it; a yaml-cpp
  // without that guard (before 0.7) would overflow the stack instead, and lacks this header.
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e))
    return "lists and maps nested deeper than " + std::to_string(deep->depth() - 1) +
           " levels, the most the YAML reader takes";
  return e.msg;
}

void fail_parse(const Reporter& rep, const YAML::ParserException& e) {
  const std::string reason = dynamic_cast<const YAML::DeepRecursion*>(&e)
                                 ? parse_reason(e)
                                 : "YAML syntax error: " + parse_reason(e);
  if (e.mark.is_null()) rep.fail_line(-1, reason);
  rep.fail_line(e.mark.line, reason, e.mark.column);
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
