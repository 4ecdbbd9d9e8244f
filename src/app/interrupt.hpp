// Stop requests by signal. SIGINT (Ctrl-C) and SIGTERM (what Slurm sends at a job's time
// limit) ask a run to stop at the end of the current step, so that it can close its videos and
// write its outputs marked interrupted; a second signal ends the process at once, leaving only
// the hidden staging folder, which the next run into the same parent folder removes.
#pragma once

namespace covsim {

/// While alive, SIGINT and SIGTERM are caught; the handlers in place before are restored on
/// destruction. One guard at a time (the command line holds it around a run or a sweep).
class InterruptGuard {
 public:
  /// `immediate_second`: a second signal ends the process by that signal's default action.
  /// Without it, every signal is only counted (a sweep forwards each to its runs).
  explicit InterruptGuard(bool immediate_second = true);
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

/// The first signal caught since the guard was made, or 0.
int interrupt_signal();

/// How many signals were caught since the guard was made.
int interrupt_count();

/// "SIGINT", "SIGTERM", or "a signal".
const char* signal_name(int sig);

}  // namespace covsim
