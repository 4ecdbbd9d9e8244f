// A sweep's runs on this machine: a pool of `covsim run` processes, N at a time, each with its
// output appended to its log; a progress line on stderr; a signal forwarded once to every run.
#pragma once

#include <filesystem>
#include <iosfwd>

#include "covsim/app/sweep_plan.hpp"

namespace covsim {

struct LocalSweep {
  int jobs = 1;        ///< runs at a time
  int threads = 1;     ///< threads within each run
  bool rerun = false;  ///< run again the runs that are complete (else they are skipped)
  bool quiet = false;  ///< no progress line, no line per failed run
};

/// Runs the plan's runs with `covsim_binary` (the sweep's folder prepared), in the plan's
/// order. Says the outcome on `out` and the progress on `err`; returns 0 every run complete, 1
/// a run failed or was interrupted, 128 + signal when the sweep was interrupted (its runs stop
/// after their step and save, marked interrupted; the runs not started stay so).
int run_sweep_locally(const SweepPlan& plan, const std::filesystem::path& covsim_binary,
                      const LocalSweep& how, std::ostream& out, std::ostream& err);

}  // namespace covsim
