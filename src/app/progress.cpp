#include "covsim/app/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace covsim {

std::string end_of_run_line(const Scene& scene, const StepRecord& last) {
  const RunCounters& c = *last.totals;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%s: t = %.1f s, E = %.3g %%, min pair distance %.3g m, min obstacle clearance "
                "%.3g m (r = %.3g m), %lld violation%s of r, %lld contact%s",
                scene.name.c_str(), last.t_end, 100.0 * last.E, c.min_pair_distance,
                c.min_obstacle_clearance, scene.avoidance.r, static_cast<long long>(c.violations),
                c.violations == 1 ? "" : "s", static_cast<long long>(c.contact_onsets),
                c.contact_onsets == 1 ? "" : "s");
  return buf;
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

Progress::Progress(bool quiet, double duration)
    : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), duration_(duration) {}

void Progress::update(const StepRecord& rec, bool force) {
  if (quiet_) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!force && since < (tty_ ? 0.2 : 5.0)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double speed = wall > 0.0 ? rec.t_end / wall : 0.0;
  const double frac = duration_ > 0.0 ? std::min(1.0, rec.t_end / duration_) : 1.0;
  const std::string left = force         ? "done in " + clock_text(wall)
                           : speed > 0.0 ? clock_text((duration_ - rec.t_end) / speed) + " left"
                                         : "";
  if (tty_) {
    const int width = 30;
    const int filled = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r[%.*s%*s] %3.0f %%  t = %.1f s  E = %.3g  %.3gx real time  %s   ",
                 filled, "##############################", width - filled, "", 100.0 * frac,
                 rec.t_end, rec.E, speed, left.c_str());
    if (force) std::fputc('\n', stderr);
  } else {
    std::fprintf(stderr, "%3.0f %%  t = %.1f of %.1f s  E = %.3g  %.3gx real time  %s\n",
                 100.0 * frac, rec.t_end, duration_, rec.E, speed, left.c_str());
  }
  std::fflush(stderr);
}

}  // namespace covsim
