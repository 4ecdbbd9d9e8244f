// What a run tells a person as it goes: a progress line with the percent done and the time
// left, and the line it ends with.
#pragma once

#include <chrono>
#include <string>

#include "covsim/app/recorder.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {

/// What a run ends with, for people: E, the closest approaches against r, the violations of r
/// and the contacts (the numbers summary.json holds in full), to three digits.
std::string end_of_run_line(const Scene& scene, const StepRecord& last);

/// Seconds as m:ss, or h:mm:ss from an hour.
std::string clock_text(double seconds);

/// Progress on stderr: a bar on a terminal, a plain line every 5 s otherwise. The time left is
/// what the pace so far gives for the rest of the duration: a run that stops once D is covered
/// may end sooner. Nothing with `quiet`.
class Progress final : public Recorder {
 public:
  Progress(bool quiet, double duration);
  void on_step(const StepRecord& rec) override { update(rec, false); }
  void on_close(const StepRecord& last, bool) override { update(last, true); }

 private:
  using Clock = std::chrono::steady_clock;
  void update(const StepRecord& rec, bool force);
  bool quiet_;
  bool tty_;
  double duration_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = Clock::now();
};

}  // namespace covsim
