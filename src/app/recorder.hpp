// One output of a run, fed every step's record and closed once: what makes a run's step a
// loop over its outputs, whatever they write (CSV logs, heatmaps, frames, progress).
#pragma once

#include <string>
#include <vector>

#include "covsim/app/step_record.hpp"
#include "covsim/io/run_log.hpp"

namespace covsim {

class Recorder {
 public:
  virtual ~Recorder() = default;
  /// After every step (step >= 1), in the order the steps are taken.
  virtual void on_step(const StepRecord& rec) = 0;
  /// The run is over at `last`; `whole` is false when its last state is not finite (a
  /// diverged run: no final rows). Finishes the output.
  virtual void on_close(const StepRecord& last, bool whole) = 0;
  /// What summary.json says of this output, after on_close: keys added to `summary`, and
  /// warnings for its `warnings`.
  virtual void summarise(JsonObject& /*summary*/, std::vector<std::string>& /*warnings*/) const {}
};

}  // namespace covsim
