#include "covsim/io/run_results.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "covsim/io/run_log.hpp"
#include "covsim/io/summary_fields.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace covsim {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// nlohmann's messages start with "[json.exception.parse_error.101] "; the rest is the reason.
std::string without_exception_tag(const std::string& what) {
  const std::size_t end = what.rfind("] ", what.find(' '));
  return what.rfind("[json.", 0) == 0 && end != std::string::npos ? what.substr(end + 2) : what;
}

// Typed access to summary.json's fields by key path; every failure names the file and the
// path (e.g. coverage.time_to_E.1%).
class Fields {
 public:
  using Path = std::vector<std::string>;

  Fields(const json& root, fs::path file) : root_(root), file_(std::move(file)) {}

  const json& at(const Path& path) const {
    const json* j = &root_;
    for (const std::string& key : path) {
      if (!j->is_object() || !j->contains(key)) fail(path, "is missing");
      j = &(*j)[key];
    }
    return *j;
  }
  std::string text(const Path& path) const {
    const json& j = at(path);
    if (!j.is_string()) fail(path, "is not a string");
    return j.get<std::string>();
  }
  std::string text_or_empty(const Path& path) const {
    const json& j = at(path);
    if (j.is_null()) return {};
    if (!j.is_string()) fail(path, "is not a string or null");
    return j.get<std::string>();
  }
  std::optional<double> number(const Path& path) const {
    const json& j = at(path);
    if (j.is_null()) return std::nullopt;
    if (!j.is_number()) fail(path, "is not a number or null");
    return j.get<double>();
  }
  /// A field later versions of schema 2 added: null where an earlier run did not write it.
  std::optional<double> number_if_written(const Path& path) const {
    const json* j = &root_;
    for (const std::string& key : path) {
      if (!j->is_object() || !j->contains(key)) return std::nullopt;
      j = &(*j)[key];
    }
    return number(path);
  }
  std::int64_t integer(const Path& path) const {
    const json& j = at(path);
    if (!j.is_number_integer()) fail(path, "is not an integer");
    return j.get<std::int64_t>();
  }
  [[noreturn]] void fail(const Path& path, const std::string& why) const {
    std::string name;
    for (const std::string& key : path) name += (name.empty() ? "" : ".") + key;
    throw RunReadError(quoted(file_) + ": field " + name + " " + why);
  }

 private:
  const json& root_;
  fs::path file_;
};

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw RunReadError("cannot read " + quoted(file));
  std::stringstream s;
  s << in.rdbuf();
  if (in.bad()) throw RunReadError("cannot read " + quoted(file));
  return s.str();
}

bool parse_number(const std::string& s, double& v) {
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && p == end;
}

}  // namespace

std::vector<fs::path> find_run_folders(const fs::path& root) {
  if (is_run_folder(root)) return {root};
  std::vector<fs::path> found;
  std::error_code ec;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec);
  const fs::recursive_directory_iterator end;
  for (; !ec && it != end; it.increment(ec)) {
    if (!it->is_directory(ec) || it->is_symlink(ec)) continue;
    if (it->path().filename().string().rfind('.', 0) == 0) {
      it.disable_recursion_pending();
    } else if (is_run_folder(it->path())) {
      found.push_back(it->path());
      it.disable_recursion_pending();  // a run's frames hold no runs
    }
  }
  if (ec)
    throw std::runtime_error("cannot list the folders below " + quoted(root) + ": " + ec.message());
  std::sort(found.begin(), found.end());
  return found;
}

RunResult read_run_result(const fs::path& dir) {
  const fs::path file = dir / "summary.json";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw RunReadError(quoted(dir) + " is a run folder without summary.json");
  }
  json root;
  try {
    root = json::parse(read_text(file));
  } catch (const json::parse_error& e) {
    throw RunReadError(quoted(file) + " is not valid JSON: " + without_exception_tag(e.what()));
  }
  if (!root.is_object()) throw RunReadError(quoted(file) + " is not a JSON object");
  const auto version = root.find("schema_version");
  if (version == root.end()) {
    throw OtherSchemaError(quoted(file) + " has no schema_version (written by a covsim before " +
                           "schema " + std::to_string(kSummarySchemaVersion) + ")");
  }
  if (!version->is_number_integer() || version->get<std::int64_t>() != kSummarySchemaVersion) {
    throw OtherSchemaError(quoted(file) + " has schema_version " + version->dump() +
                           "; this covsim reads schema " + std::to_string(kSummarySchemaVersion));
  }

  const Fields f(root, file);
  RunResult r;
  r.folder = dir;
  const std::string status = f.text({"status"});
  bool known = false;
  for (RunStatus s : {RunStatus::complete, RunStatus::interrupted, RunStatus::failed}) {
    if (status == to_string(s)) {
      r.status = s;
      known = true;
    }
  }
  if (!known) f.fail({"status"}, "is '" + status + "', not complete, interrupted or failed");
  // The marker is written last, at the rename: a disagreement means the folder was altered.
  const std::optional<RunMarker> marker = read_run_marker(dir);
  if (!marker || marker->status != r.status) {
    throw RunReadError(quoted(file) + " says status " + status + " but " +
                       quoted(dir / kRunMarker) + " says " +
                       (marker ? to_string(marker->status) : "nothing readable"));
  }
  r.stop_reason = f.text_or_empty({"failure"});
  if (r.stop_reason.empty() && root.contains("interrupted_by")) {
    r.stop_reason = f.text_or_empty({"interrupted_by"});
  }
  r.scene = f.text({"scene"});
  r.scene_hash = f.text({"scene_hash"});
  r.seed = f.integer({"seed"});
  const json& command = f.at({"command_line"});
  if (!command.is_array()) f.fail({"command_line"}, "is not an array of strings");
  for (const json& word : command) {
    if (!word.is_string()) f.fail({"command_line"}, "is not an array of strings");
    r.command_line.push_back(word.get<std::string>());
  }
  const json& overrides = f.at({"overrides"});
  if (!overrides.is_object()) f.fail({"overrides"}, "is not an object");
  for (const auto& [key, value] : overrides.items()) {
    r.overrides[key] = value.is_string() ? value.get<std::string>() : value.dump();
  }
  r.host = f.text({"host"});
  r.started_at = f.text({"started_at"});
  r.ended_at = f.text({"ended_at"});
  for (const std::vector<SummaryField>* table : {&summary_settings(), &summary_metrics()}) {
    for (const SummaryField& field : *table) {
      r.*field.value =
          field.always_written ? f.number(field.path) : f.number_if_written(field.path);
    }
  }
  return r;
}

Series read_error_series(const fs::path& dir) {
  const fs::path file = dir / "global.csv";
  std::ifstream in(file);
  if (!in) throw RunReadError("cannot read " + quoted(file));
  std::string line;
  const std::string header = std::string(kGlobalHeader).substr(0, 4);  // "t,E,"
  if (!std::getline(in, line) || line.rfind(header, 0) != 0) {
    throw RunReadError(quoted(file) + " does not start with the header " + kGlobalHeader);
  }
  Series s;
  for (int number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::string t_text;
    std::string e_text;
    std::getline(fields, t_text, ',');
    std::getline(fields, e_text, ',');
    double t = 0.0;
    double e = 0.0;
    if (!parse_number(t_text, t) || !parse_number(e_text, e) ||
        (!s.t.empty() && !(t > s.t.back()))) {
      throw RunReadError(quoted(file) + " line " + std::to_string(number) +
                         ": not an increasing time t and a number E");
    }
    s.t.push_back(t);
    s.y.push_back(e);
  }
  if (in.bad()) throw RunReadError("cannot read " + quoted(file));
  if (s.t.empty()) throw RunReadError(quoted(file) + " has no rows");
  return s;
}

}  // namespace covsim
