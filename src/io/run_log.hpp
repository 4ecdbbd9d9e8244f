// The run's logs: CSV rows with fixed, lossless number formatting (the same run gives the
// same bytes) and a small ordered JSON writer for summary.json.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "covsim/core/geometry.hpp"
#include "covsim/core/supervisor.hpp"

namespace covsim {

/// One robot at one record time (timeseries.csv).
struct RobotRow {
  double t;          ///< s
  int robot;         ///< 0 .. N-1
  Pose pose;         ///< m, m, rad
  double u;          ///< m/s
  double omega;      ///< rad/s
  const char* mode;  ///< to_string(AgentMode)
  double e;          ///< the robot's own coverage error e_i, m^2
  double law_u;      ///< the controller's own law before any rule, m/s
  double law_omega;  ///< rad/s
  std::string cuts;  ///< the rules that changed the command after the law, '+'-joined
};

/// The team at one record time (global.csv).
struct GlobalRow {
  double t;                       ///< s
  double E;                       ///< fraction of D with global Q < C*
  double min_pair_distance;       ///< m; inf with fewer than two robots
  double min_obstacle_clearance;  ///< m, centre to obstacle surface; inf without obstacles
  int contacts;                   ///< body contacts in this record interval
};

inline constexpr char kTimeseriesHeader[] = "t,robot,x,y,theta,u,omega,mode,e,law_u,law_omega,cuts";
inline constexpr char kGlobalHeader[] = "t,E,min_pair_distance,min_obstacle_clearance,contacts";
inline constexpr char kEventsHeader[] = "t,kind,robot,x,y,random";

/// A double as the shortest text that reads back (strtod, std::from_chars) to the same
/// double: std::to_chars without precision, fixed or scientific ("1", "0.1", "1e-300",
/// "-0"), so logged numbers round-trip exactly. "nan", "inf", "-inf" for the non-finite.
/// Locale-free.
std::string format_double(double v);

/// A simulated time for the logs' t columns, to the nanosecond with trailing zeros dropped:
/// "5.1", not format_double's "5.1000000000000005" for 510 steps of 0.01 s. A time is a whole
/// number of steps, so round(t / dt) reads the step back; "nan", "inf" for the non-finite.
std::string format_time(double t);

/// A body's name in contacts.csv: robot_<i>, obstacle_<i>, wall_<i>.
std::string body_name(HitKind kind, int id);

std::string format_robot_row(const RobotRow& r);  ///< kTimeseriesHeader's columns
/// The row at the end of a run: the last pose and e_i, no command (u, omega empty), mode `end`.
std::string format_final_robot_row(double t, int robot, const Pose& pose, double e);
std::string format_global_row(const GlobalRow& r);  ///< kGlobalHeader's columns
/// kEventsHeader's columns; kind is activated|sent|sent_alone|arrived|resumed|gave_up (robot
/// -1 for activated), random is 0 or 1.
std::string format_event_row(const SupervisorEvent& e);

/// A CSV file written row by row: the header line on open, then one line per row() ("\n"
/// appended). Every failure (open, write, flush, close: a full disk included) throws
/// std::runtime_error naming the file. The destructor closes without throwing.
class CsvLog {
 public:
  CsvLog(std::filesystem::path file, const std::string& header_line);
  ~CsvLog();
  CsvLog(CsvLog&& other) noexcept;
  CsvLog& operator=(CsvLog&& other) noexcept;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  void row(const std::string& line);
  /// Pushes buffered rows to the OS and checks for errors.
  void flush();
  /// Flushes and closes; a second call is a no-op.
  void close();
  const std::filesystem::path& file() const { return file_; }

 private:
  [[noreturn]] void fail(const char* what, int err);

  std::filesystem::path file_;
  std::FILE* f_ = nullptr;
};

/// An ordered JSON object, written by nlohmann-json: keys in insertion order (adding a key
/// again replaces its value in place), doubles as the shortest text that reads back, the
/// non-finite as null, invalid UTF-8 replaced by U+FFFD.
class JsonObject {
 public:
  JsonObject();
  ~JsonObject();
  JsonObject(const JsonObject& other);
  JsonObject& operator=(const JsonObject& other);
  /// Leaves `other` an empty object (which allocates, so not noexcept).
  JsonObject(JsonObject&& other);
  JsonObject& operator=(JsonObject&& other) noexcept;

  JsonObject& add(const std::string& key, double v);
  JsonObject& add(const std::string& key, bool v);
  JsonObject& add(const std::string& key, const std::string& v);
  JsonObject& add(const std::string& key, const char* v);
  JsonObject& add(const std::string& key, const JsonObject& v);
  JsonObject& add(const std::string& key, const std::vector<double>& v);
  JsonObject& add(const std::string& key, const std::vector<std::string>& v);
  JsonObject& add(const std::string& key, const std::vector<JsonObject>& v);
  /// Any integer type but bool (int, std::int64_t, std::size_t ...), written exactly.
  template <typename T,
            typename = std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>>>
  JsonObject& add(const std::string& key, T v) {
    if constexpr (std::is_signed_v<T>) {
      return add_integer(key, static_cast<std::int64_t>(v));
    } else {
      return add_unsigned(key, static_cast<std::uint64_t>(v));
    }
  }
  JsonObject& add_null(const std::string& key);
  /// Every key of `other`, in its order, as add() would put it.
  JsonObject& merge(const JsonObject& other);

  bool empty() const;
  std::size_t size() const;

  /// The object as text; indent > 0 pretty-prints with that many spaces a level, indent <= 0
  /// gives one line. No trailing newline.
  std::string dump(int indent = 2) const;

 private:
  JsonObject& add_integer(const std::string& key, std::int64_t v);
  JsonObject& add_unsigned(const std::string& key, std::uint64_t v);

  struct Value;  // the document, kept out of this header
  std::unique_ptr<Value> v_;
};

/// `s` as a JSON string literal, quotes included.
std::string json_quote(const std::string& s);

}  // namespace covsim
