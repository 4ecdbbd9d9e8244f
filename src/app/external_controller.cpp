#include "covsim/app/external_controller.hpp"

#include <cmath>

#include "covsim/io/run_log.hpp"

namespace covsim {

ExternallyDriven::ExternallyDriven(Controller& scene_controller,
                                   std::shared_ptr<ExternalController> external,
                                   std::vector<bool> drives)
    : scene_(scene_controller), external_(std::move(external)), drives_(std::move(drives)) {}

ControlOutput ExternallyDriven::command(const RobotView& view) {
  if (!drives_[view.id]) return scene_.command(view);
  std::vector<ControlOutput> out;
  command_all(TeamView{view.t, view.dt}, {view}, out);
  return out.front();
}

void ExternallyDriven::command_all(const TeamView& team, const std::vector<RobotView>& views,
                                   std::vector<ControlOutput>& out) {
  auto scene_command = [&](const RobotView& v) {
    try {
      return scene_.command(v);
    } catch (const std::exception& e) {
      throw RobotCommandError(v.id, e.what());
    }
  };
  out.assign(views.size(), ControlOutput{});
  views_.clear();
  std::vector<std::size_t> slot;  // where each external robot's output goes in `out`
  for (std::size_t k = 0; k < views.size(); ++k) {
    if (drives_[views[k].id]) {
      views_.push_back(views[k]);
      slot.push_back(k);
    } else {
      out[k] = scene_command(views[k]);
    }
  }
  if (views_.empty()) return;
  outputs_.assign(views_.size(), ControlOutput{});
  answered_.assign(views_.size(), ControlOutput{});
  asked_.assign(views_.size(), false);
  const std::function<ControlOutput(std::size_t)> ask = [&](std::size_t k) {
    if (k >= views_.size())
      throw std::out_of_range("scene_command(" + std::to_string(k) +
                              "): the external controller drives " + std::to_string(views_.size()) +
                              " robots");
    answered_[k] = scene_command(views_[k]);
    asked_[k] = true;
    return answered_[k];
  };
  const std::int64_t step = team.dt > 0.0 ? std::llround(team.t / team.dt) + 1 : 0;
  auto robots = [&] {
    std::string ids;
    for (const RobotView& v : views_) ids += (ids.empty() ? "" : ", ") + std::to_string(v.id);
    return "[" + ids + "]";
  };
  // RobotCommandError names the robot already and ControllerStop is no failure; anything else
  // is the external controller's.
  try {
    external_->command(team, views_, ask, outputs_);
  } catch (const RobotCommandError&) {
    throw;
  } catch (const ControllerError&) {
    throw;
  } catch (const ControllerStop&) {
    throw;
  } catch (const std::exception& e) {
    throw ControllerError("the external controller failed for robots " + robots() + " at step " +
                              std::to_string(step) + " (t = " + format_double(team.t) +
                              " s): " + e.what(),
                          views_.front().id, step);
  }
  if (outputs_.size() != views_.size())
    throw ControllerError("the external controller gave " + std::to_string(outputs_.size()) +
                              " commands for " + std::to_string(views_.size()) +
                              " robots at step " + std::to_string(step),
                          views_.front().id, step);
  for (std::size_t k = 0; k < views_.size(); ++k) {
    const bool same = asked_[k] && outputs_[k].cmd.u == answered_[k].cmd.u &&
                      outputs_[k].cmd.omega == answered_[k].cmd.omega;
    ControlOutput o = same ? answered_[k] : outputs_[k];
    if (!same) o.label = "external";
    out[slot[k]] = o;
  }
}

}  // namespace covsim
