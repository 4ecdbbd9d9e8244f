#include "covsim/io/frame_index.hpp"

#include <cstdio>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace covsim {
namespace {

std::string numbered(const std::string& folder, std::int64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(frame));
  return folder + "/" + name;
}

}  // namespace

std::string format_frame_index_row(const FrameIndexRow& r) {
  return std::to_string(r.frame) + ',' + format_time(r.t) + ',' + std::to_string(r.robot) + ',' +
         format_double(r.pose.x) + ',' + format_double(r.pose.y) + ',' +
         format_double(r.pose.theta) + ',' + r.file + ',' + r.depth;
}

std::string robot_frame_file(std::size_t robot, std::int64_t frame, bool png, bool video) {
  if (png) return numbered("robot_" + std::to_string(robot), frame);
  if (video) return "../video/robots.mp4";
  return {};
}

std::string robot_depth_file(std::size_t robot, std::int64_t frame) {
  return numbered("robot_" + std::to_string(robot) + "_depth", frame);
}

FrameIndex::FrameIndex(std::filesystem::path file) : file_(std::move(file)) {
  partial_ = file_.parent_path() / ("." + file_.filename().string() + ".partial");
  std::error_code ec;
  if (file_.has_parent_path()) std::filesystem::create_directories(file_.parent_path(), ec);
  if (ec) {
    throw std::runtime_error("cannot write '" + file_.string() +
                             "': cannot create its folder: " + ec.message());
  }
  log_.emplace(partial_, kFrameIndexHeader);
}

FrameIndex::~FrameIndex() {
  if (!log_) return;
  log_.reset();
  std::error_code ec;
  std::filesystem::remove(partial_, ec);  // best effort: a destructor never throws
}

void FrameIndex::row(const FrameIndexRow& r) {
  if (!log_) throw std::runtime_error("cannot write '" + file_.string() + "': the index is closed");
  if (r.file.find_first_of(",\n") != std::string::npos ||
      r.depth.find_first_of(",\n") != std::string::npos) {
    throw std::invalid_argument("cannot write '" + file_.string() + "': file name '" + r.file +
                                "' or '" + r.depth + "' holds a comma or a line break");
  }
  log_->row(format_frame_index_row(r));
  ++rows_;
}

void FrameIndex::close() {
  if (!log_) return;
  log_->close();
  log_.reset();
  std::error_code ec;
  std::filesystem::rename(partial_, file_, ec);
  if (ec) {
    std::error_code rm;
    std::filesystem::remove(partial_, rm);
    throw std::runtime_error("cannot write '" + file_.string() + "': rename from '" +
                             partial_.string() + "' failed: " + ec.message());
  }
}

}  // namespace covsim
