// The outputs of a run as Recorders, each in its own file of the run's folder: the CSV logs
// (timeseries, global, contacts, modes, events), the chatter count, the heatmaps and the
// camera frames.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "covsim/app/recorder.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {

class Renderer;

class FrameRecorder;

/// The logs and the heatmaps every run writes into `dir`, in the order they are fed. `first`
/// is the record of the state before the first step (global.csv's first row, heatmaps at
/// t = 0).
std::vector<std::unique_ptr<Recorder>> make_run_outputs(const Scene& scene,
                                                        const std::filesystem::path& dir,
                                                        const StepRecord& first);

/// The camera frames as a Recorder (the frame at t = 0 taken now); `render_summary` is
/// summary.json's render object.
class FramesOutput final : public Recorder {
 public:
  FramesOutput(const Scene& scene, const std::filesystem::path& dir,
               std::shared_ptr<Renderer> renderer, const StepRecord& first);
  ~FramesOutput() override;
  void on_step(const StepRecord& rec) override;
  void on_close(const StepRecord& last, bool whole) override;
  void summarise(JsonObject& summary, std::vector<std::string>& warnings) const override;
  JsonObject render_summary() const;
  std::string device_line() const;

 private:
  std::unique_ptr<FrameRecorder> frames_;
};

}  // namespace covsim
