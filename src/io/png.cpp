#include "covsim/io/png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "covsim/io/output_dir.hpp"

namespace fs = std::filesystem;

namespace covsim {

namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string size_string(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// A read-only header over the frame's bytes (OpenCV takes a non-const pointer; nothing writes).
cv::Mat as_mat(const BgrImage& f) {
  return cv::Mat(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.pixels.data()));
}

void write_png(const fs::path& file, const cv::Mat& img) {
  std::vector<uchar> buf;
  std::string reason = "encoder failed";
  bool ok = false;
  try {
    ok = cv::imencode(".png", img, buf, {cv::IMWRITE_PNG_COMPRESSION, 1});
  } catch (const cv::Exception& e) {
    reason = e.what();
  }
  if (!ok) throw std::runtime_error("cannot write " + quoted(file) + ": PNG " + reason);
  write_file_atomic(file, std::string(buf.begin(), buf.end()));
}

}  // namespace

std::string frame_problem(const BgrImage& f, int w, int h) {
  if (f.width <= 0 || f.height <= 0)
    return "frame size " + size_string(f.width, f.height) + " is empty";
  if (f.pixels.size() != f.value_count()) {
    return "frame buffer holds " + std::to_string(f.pixels.size()) + " bytes, " +
           size_string(f.width, f.height) + " BGR needs " + std::to_string(f.value_count());
  }
  if (w != 0 && (f.width != w || f.height != h)) {
    return "frame size " + size_string(f.width, f.height) + " differs from " + size_string(w, h);
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// PngSequence

PngSequence::PngSequence(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) {
    throw std::runtime_error("cannot create frame folder " + quoted(dir_) + ": " +
                             (ec ? ec.message() : std::string("not a folder")));
  }
}

fs::path PngSequence::file(std::int64_t index) const {
  char name[32];
  std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(index));
  return dir_ / name;
}

void PngSequence::write(const BgrImage& frame) {
  const fs::path f = file(frames_);
  const std::string problem = frame_problem(frame, width_, height_);
  if (!problem.empty()) throw std::runtime_error("cannot write " + quoted(f) + ": " + problem);
  write_png(f, as_mat(frame));
  width_ = frame.width;
  height_ = frame.height;
  ++frames_;
}

// ---------------------------------------------------------------------------------------------
// Depth PNG

void write_depth_png(const fs::path& file, const DepthImage& depth) {
  if (depth.width <= 0 || depth.height <= 0) {
    throw std::invalid_argument("depth image " + quoted(file) + ": size " +
                                size_string(depth.width, depth.height) + " is empty");
  }
  const std::size_t n = depth.value_count();
  if (depth.pixels.size() != n) {
    throw std::invalid_argument("depth image " + quoted(file) + ": " +
                                std::to_string(depth.pixels.size()) + " values for " +
                                size_string(depth.width, depth.height));
  }
  cv::Mat mm(depth.height, depth.width, CV_16UC1);
  auto* out = mm.ptr<std::uint16_t>();
  for (std::size_t i = 0; i < n; ++i) {
    const float m = depth.pixels[i];
    if (!(m > 0.0f) || !std::isfinite(m)) {
      out[i] = 0;
      continue;
    }
    // A positive depth never rounds to 0, which means "nothing".
    const double v = std::clamp(std::round(static_cast<double>(m) * 1000.0), 1.0, 65535.0);
    out[i] = static_cast<std::uint16_t>(v);
  }
  write_png(file, mm);
}

DepthMmImage read_depth_png(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw std::runtime_error("cannot read " + quoted(file) + ": no such file");
  cv::Mat img;
  std::string reason = "not a readable image";
  try {
    img = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    reason = e.what();
  }
  if (img.empty()) throw std::runtime_error("cannot read " + quoted(file) + ": " + reason);
  if (img.type() != CV_16UC1) {
    throw std::runtime_error("cannot read " + quoted(file) + ": not a 16-bit single-channel image");
  }
  if (!img.isContinuous()) img = img.clone();
  const auto* p = img.ptr<std::uint16_t>();
  return {img.cols, img.rows, std::vector<std::uint16_t>(p, p + img.total())};
}

}  // namespace covsim
