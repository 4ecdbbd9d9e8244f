#include "io/run_log.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

void newline(std::string& out, int indent, int level) {
  if (indent <= 0) return;
  out += '\n';
  out.append(static_cast<std::size_t>(indent) * static_cast<std::size_t>(level), ' ');
}

}  // namespace

std::string json_quote(const std::string& s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += ch;  // UTF-8 passes through
        }
    }
  }
  out += '"';
  return out;
}

JsonObject::Entry& JsonObject::slot(const std::string& key) {
  for (Entry& e : entries_) {
    if (e.key == key) {
      e = Entry{};
      e.key = key;
      return e;
    }
  }
  entries_.emplace_back();
  entries_.back().key = key;
  return entries_.back();
}

JsonObject& JsonObject::merge(const JsonObject& other) {
  for (const Entry& e : other.entries_) slot(e.key) = e;
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, double v) {
  slot(key).scalar = json_number(v);
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, bool v) {
  slot(key).scalar = v ? "true" : "false";
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, const std::string& v) {
  slot(key).scalar = json_quote(v);
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, const char* v) {
  if (v == nullptr) return add_null(key);
  return add(key, std::string(v));
}

JsonObject& JsonObject::add_integer(const std::string& key, std::int64_t v) {
  slot(key).scalar = std::to_string(v);
  return *this;
}

JsonObject& JsonObject::add_unsigned(const std::string& key, std::uint64_t v) {
  slot(key).scalar = std::to_string(v);
  return *this;
}

JsonObject& JsonObject::add_null(const std::string& key) {
  slot(key).scalar = "null";
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, const JsonObject& v) {
  JsonObject copy = v;  // v may be *this or live inside it
  Entry& e = slot(key);
  e.kind = Entry::Kind::object;
  e.objects.push_back(std::move(copy));
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, const std::vector<double>& v) {
  std::vector<std::string> tokens;
  tokens.reserve(v.size());
  for (double x : v) tokens.push_back(json_number(x));
  Entry& e = slot(key);
  e.kind = Entry::Kind::array;
  e.tokens = std::move(tokens);
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, const std::vector<std::string>& v) {
  std::vector<std::string> tokens;
  tokens.reserve(v.size());
  for (const std::string& x : v) tokens.push_back(json_quote(x));
  Entry& e = slot(key);
  e.kind = Entry::Kind::array;
  e.tokens = std::move(tokens);
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, const std::vector<JsonObject>& v) {
  std::vector<JsonObject> copy = v;
  Entry& e = slot(key);
  e.kind = Entry::Kind::array;
  e.objects = std::move(copy);
  return *this;
}

void JsonObject::dump_to(std::string& out, int indent, int level) const {
  if (entries_.empty()) {
    out += "{}";
    return;
  }
  const char* colon = indent > 0 ? ": " : ":";
  out += '{';
  bool first = true;
  for (const Entry& e : entries_) {
    if (!first) out += ',';
    first = false;
    newline(out, indent, level + 1);
    out += json_quote(e.key);
    out += colon;
    switch (e.kind) {
      case Entry::Kind::scalar:
        out += e.scalar;
        break;
      case Entry::Kind::object:
        e.objects.front().dump_to(out, indent, level + 1);
        break;
      case Entry::Kind::array:
        if (e.tokens.empty() && e.objects.empty()) {
          out += "[]";
        } else if (!e.tokens.empty()) {
          // Scalars stay on one line: short arrays of times or values read better that way.
          out += '[';
          for (std::size_t i = 0; i < e.tokens.size(); ++i) {
            if (i > 0) out += indent > 0 ? ", " : ",";
            out += e.tokens[i];
          }
          out += ']';
        } else {
          out += '[';
          for (std::size_t i = 0; i < e.objects.size(); ++i) {
            if (i > 0) out += ',';
            newline(out, indent, level + 2);
            e.objects[i].dump_to(out, indent, level + 2);
          }
          newline(out, indent, level + 1);
          out += ']';
        }
        break;
    }
  }
  newline(out, indent, level);
  out += '}';
}

std::string JsonObject::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

}  // namespace covsim
