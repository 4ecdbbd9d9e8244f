// Overrides: `key.path=value` text, parsed once, applied to the YAML tree of a scene.
#include "covsim/io/scene_overrides.hpp"

#include <algorithm>
#include <charconv>
#include <vector>

#include "covsim/io/yaml_fields.hpp"

namespace covsim {
namespace {

using yaml_fields::join_path;

constexpr std::size_t kMaxOverrideNodes = 100000;  // an override value, aliases expanded

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    out.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

bool parse_index(const std::string& s, std::size_t& idx) {
  if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), idx);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

struct TooLarge {};

/// A copy without source marks: the value's own one-line text must not read as a file line.
/// The copy expands aliases, so it is bounded by `budget` nodes (an alias bomb is refused).
YAML::Node unmarked(const YAML::Node& n, std::size_t& budget) {
  if (budget == 0) throw TooLarge{};
  --budget;
  YAML::Node out;
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      out = YAML::Node(n.Scalar());
      break;
    case YAML::NodeType::Sequence:
      out = YAML::Node(YAML::NodeType::Sequence);
      for (const YAML::Node& e : n) out.push_back(unmarked(e, budget));
      break;
    case YAML::NodeType::Map:
      out = YAML::Node(YAML::NodeType::Map);
      for (auto it = n.begin(); it != n.end(); ++it)
        out.force_insert(unmarked(it->first, budget), unmarked(it->second, budget));
      break;
    default:
      out = YAML::Node(YAML::NodeType::Null);
      break;
  }
  out.SetTag(n.Tag());  // keeps quoted scalars ("!") apart from plain ones ("?")
  return out;
}

/// `origin` prefixes the messages when the override is applied to a file (empty: at parse time).
YAML::Node parse_override_value(const Override& o, const std::string& origin) {
  const std::string at = origin.empty() ? "" : origin + ": ";
  std::size_t budget = kMaxOverrideNodes;
  try {
    return unmarked(YAML::Load(o.value), budget);
  } catch (const YAML::ParserException& e) {
    throw SceneError(at + "override '" + o.path + "=" + o.value +
                     "': value is not valid YAML: " + yaml_fields::parse_reason(e));
  } catch (const YAML::Exception& e) {
    throw SceneError(at + "override '" + o.path + "=" + o.value +
                     "': value is not valid YAML: " + e.msg);
  } catch (const TooLarge&) {
    throw SceneError(at + "override '" + o.path + "': the value expands to more than " +
                     std::to_string(kMaxOverrideNodes) + " YAML nodes (aliases included)");
  }
}

}  // namespace

void apply_override(YAML::Node& root, const Override& o, const std::string& origin) {
  const std::string what = origin + ": override '" + o.path + "=" + o.value + "'";
  const YAML::Node value = parse_override_value(o, origin);
  const std::vector<std::string> comps = split_path(o.path);
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node cur = root;
  std::string walked;
  for (std::size_t i = 0; i < comps.size(); ++i) {
    const std::string& c = comps[i];
    const bool last = i + 1 == comps.size();
    const std::string here = join_path(walked, c);
    if (cur.IsSequence()) {
      std::size_t idx = 0;
      if (!parse_index(c, idx))
        throw SceneError(what + ": " + walked + " is a list; '" + c + "' is not an index");
      if (idx > cur.size() || (idx == cur.size() && !last))
        throw SceneError(what + ": " + here + ": index out of range (list has " +
                         std::to_string(cur.size()) + " entries)");
      if (last) {
        if (idx == cur.size())
          cur.push_back(value);
        else
          cur[idx] = value;
        return;
      }
      YAML::Node next = cur[idx];
      cur.reset(next);
    } else if (cur.IsMap() || cur.IsNull()) {
      if (last) {
        cur[c] = value;
        return;
      }
      if (!cur[c] || cur[c].IsNull()) cur[c] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = cur[c];
      cur.reset(next);  // rebinding; operator= would overwrite the parent's entry
    } else {
      throw SceneError(what + ": " + walked + " is a single value, so it has no '" + c + "'");
    }
    walked = here;
  }
}

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  const auto malformed = [&](const std::string& why) {
    return SceneError("malformed override '" + text + "': " + why +
                      " (expected key.path=value, e.g. sensing.range=5)");
  };
  if (eq == std::string::npos) throw malformed("no '='");
  Override o;
  o.path = text.substr(0, eq);
  o.value = text.substr(eq + 1);
  const auto trim = [](std::string& s) {
    const char* ws = " \t";
    const std::size_t b = s.find_first_not_of(ws);
    s = b == std::string::npos ? std::string() : s.substr(b, s.find_last_not_of(ws) - b + 1);
  };
  trim(o.path);
  if (o.path.empty()) throw malformed("empty key path");
  for (const std::string& c : split_path(o.path)) {
    if (c.empty()) throw malformed("empty component in key path '" + o.path + "'");
    if (c.find_first_of(" \t") != std::string::npos)
      throw malformed("whitespace in key path '" + o.path + "'");
  }
  std::string v = o.value;
  trim(v);
  if (v.empty()) throw malformed("empty value");
  parse_override_value(o, "");  // syntax check now, applied later
  return o;
}

}  // namespace covsim
