#include "covsim/io/run_log.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace covsim {

std::string body_name(HitKind kind, int id) {
  switch (kind) {
    case HitKind::robot:
      return "robot_" + std::to_string(id);
    case HitKind::obstacle:
      return "obstacle_" + std::to_string(id);
    case HitKind::wall:
      return "wall_" + std::to_string(id);
    case HitKind::none:
      break;
  }
  return "none";
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // std::to_chars without a precision gives the shortest text that reads back (strtod,
  // from_chars) to the same double, in fixed or scientific form, whichever is shorter; it
  // never consults the locale. 1.0 gives "1", 0.1 gives "0.1", -0.0 gives "-0".
  char buf[32];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  if (r.ec != std::errc{}) throw std::logic_error("format_double: buffer too small");
  return std::string(buf, r.ptr);
}

std::string format_time(double t) {
  if (!std::isfinite(t)) return format_double(t);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9f", t);
  std::string s = buf;
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string format_robot_row(const RobotRow& r) {
  std::string s;
  s.reserve(96);
  s += format_time(r.t);
  s += ',';
  s += std::to_string(r.robot);
  for (double v : {r.pose.x, r.pose.y, r.pose.theta, r.u, r.omega}) {
    s += ',';
    s += format_double(v);
  }
  s += ',';
  s += r.mode != nullptr ? r.mode : "";
  s += ',';
  s += format_double(r.e);
  s += ',';
  s += format_double(r.law_u);
  s += ',';
  s += format_double(r.law_omega);
  s += ',';
  s += r.cuts;
  return s;
}

std::string format_final_robot_row(double t, int robot, const Pose& pose, double e) {
  std::string s = format_time(t) + ',' + std::to_string(robot);
  for (double v : {pose.x, pose.y, pose.theta}) s += ',' + format_double(v);
  return s + ",,,end," + format_double(e) + ",,,";
}

std::string format_global_row(const GlobalRow& r) {
  return format_time(r.t) + ',' + format_double(r.E) + ',' + format_double(r.min_pair_distance) +
         ',' + format_double(r.min_obstacle_clearance) + ',' + std::to_string(r.contacts);
}

namespace {
const char* kind_name(SupervisorEvent::Kind k) {
  switch (k) {
    case SupervisorEvent::Kind::activated:
      return "activated";
    case SupervisorEvent::Kind::sent:
      return "sent";
    case SupervisorEvent::Kind::sent_alone:
      return "sent_alone";
    case SupervisorEvent::Kind::arrived:
      return "arrived";
    case SupervisorEvent::Kind::resumed:
      return "resumed";
    case SupervisorEvent::Kind::gave_up:
      return "gave_up";
  }
  return "unknown";
}
}  // namespace

std::string format_event_row(const SupervisorEvent& e) {
  return format_time(e.t) + ',' + kind_name(e.kind) + ',' + std::to_string(e.agent) + ',' +
         format_double(e.waypoint.x()) + ',' + format_double(e.waypoint.y()) + ',' +
         (e.random_pick ? "1" : "0");
}

// ---------------------------------------------------------------------------------------------

CsvLog::CsvLog(std::filesystem::path file, const std::string& header_line)
    : file_(std::move(file)) {
  f_ = std::fopen(file_.c_str(), "wb");
  if (f_ == nullptr) fail("cannot open for writing", errno);
  row(header_line);
}

CsvLog::~CsvLog() {
  if (f_ != nullptr) std::fclose(f_);  // errors are reported by close(), never here
}

CsvLog::CsvLog(CsvLog&& other) noexcept : file_(std::move(other.file_)), f_(other.f_) {
  other.f_ = nullptr;
}

CsvLog& CsvLog::operator=(CsvLog&& other) noexcept {
  if (this != &other) {
    if (f_ != nullptr) std::fclose(f_);
    file_ = std::move(other.file_);
    f_ = other.f_;
    other.f_ = nullptr;
  }
  return *this;
}

void CsvLog::fail(const char* what, int err) {
  if (f_ != nullptr) {
    std::fclose(f_);
    f_ = nullptr;
  }
  throw std::runtime_error("cannot write '" + file_.string() + "': " + what + ": " +
                           std::strerror(err != 0 ? err : EIO));
}

void CsvLog::row(const std::string& line) {
  if (f_ == nullptr) {
    throw std::runtime_error("cannot write '" + file_.string() + "': the log is closed");
  }
  errno = 0;
  if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fputc('\n', f_) == EOF) {
    fail("write failed", errno);
  }
}

void CsvLog::flush() {
  if (f_ == nullptr) return;
  errno = 0;
  if (std::fflush(f_) != 0 || std::ferror(f_) != 0) fail("flush failed", errno);
}

void CsvLog::close() {
  if (f_ == nullptr) return;
  flush();
  std::FILE* f = f_;
  f_ = nullptr;
  errno = 0;
  if (std::fclose(f) != 0) {
    throw std::runtime_error("cannot write '" + file_.string() +
                             "': close failed: " + std::strerror(errno != 0 ? errno : EIO));
  }
}

// ---------------------------------------------------------------------------------------------

namespace {

// Shortest "%.Ng" (N = 15..17) that reads back to the same double; null for non-finite.
}  // namespace

namespace {

using Json = nlohmann::ordered_json;

std::string dump_json(const Json& j, int indent) {
  return j.dump(indent > 0 ? indent : -1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace

std::string json_quote(const std::string& s) { return dump_json(Json(s), -1); }

struct JsonObject::Value {
  Json j = Json::object();
};

JsonObject::JsonObject() : v_(std::make_unique<Value>()) {}
JsonObject::~JsonObject() = default;
JsonObject::JsonObject(const JsonObject& other) : v_(std::make_unique<Value>(*other.v_)) {}
JsonObject& JsonObject::operator=(const JsonObject& other) {
  if (this != &other) v_ = std::make_unique<Value>(*other.v_);
  return *this;
}
JsonObject::JsonObject(JsonObject&& other) : v_(std::move(other.v_)) {
  other.v_ = std::make_unique<Value>();
}
JsonObject& JsonObject::operator=(JsonObject&& other) noexcept {
  std::swap(v_, other.v_);
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, double v) {
  // nlohmann writes a non-finite double as null too; said here because the files rely on it.
  v_->j[key] = std::isfinite(v) ? Json(v) : Json(nullptr);
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, bool v) {
  v_->j[key] = v;
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::string& v) {
  v_->j[key] = v;
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, const char* v) {
  if (v == nullptr) return add_null(key);
  return add(key, std::string(v));
}
JsonObject& JsonObject::add_integer(const std::string& key, std::int64_t v) {
  v_->j[key] = v;
  return *this;
}
JsonObject& JsonObject::add_unsigned(const std::string& key, std::uint64_t v) {
  v_->j[key] = v;
  return *this;
}
JsonObject& JsonObject::add_null(const std::string& key) {
  v_->j[key] = nullptr;
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, const JsonObject& v) {
  Json copy = v.v_->j;  // v may be *this
  v_->j[key] = std::move(copy);
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? Json(x) : Json(nullptr));
  v_->j[key] = std::move(a);
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::vector<std::string>& v) {
  v_->j[key] = v;
  return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::vector<JsonObject>& v) {
  Json a = Json::array();
  for (const JsonObject& o : v) a.push_back(o.v_->j);
  v_->j[key] = std::move(a);
  return *this;
}
JsonObject& JsonObject::merge(const JsonObject& other) {
  const Json copy = other.v_->j;  // other may be *this
  for (const auto& [key, value] : copy.items()) v_->j[key] = value;
  return *this;
}

bool JsonObject::empty() const { return v_->j.empty(); }
std::size_t JsonObject::size() const { return v_->j.size(); }

std::string JsonObject::dump(int indent) const { return dump_json(v_->j, indent); }

}  // namespace covsim
