#include "io/video.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "io/output_dir.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string size_string(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Empty when `f` is a well-formed frame of `w` x `h` (any size when w == 0), else why not.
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

int fourcc_of(const std::string& s) { return cv::VideoWriter::fourcc(s[0], s[1], s[2], s[3]); }

}  // namespace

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

// ---------------------------------------------------------------------------------------------
// VideoFile

struct VideoFile::Impl {
  fs::path path;
  int width = 0;
  int height = 0;
  int enc_width = 0;
  int enc_height = 0;
  double fps = 0.0;
  std::string fourcc;
  std::string backend;
  std::string warning;
  std::int64_t frames = 0;
  bool closed = false;
  cv::VideoWriter writer;
  cv::Mat padded;  // enc_height x enc_width, black outside the frame; only for odd sizes

  void warn(const std::string& w) { warning += (warning.empty() ? "" : "; ") + w; }
};

VideoFile::VideoFile(fs::path file, int width, int height, double fps,
                     const std::string& first_choice)
    : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("video " + quoted(file) + ": size " + size_string(width, height) +
                                " is empty");
  }
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::invalid_argument("video " + quoted(file) + ": fps " + std::to_string(fps) +
                                " is not positive");
  }
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  m.fps = fps;

  if (file.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (ec) {
      throw std::runtime_error("cannot create video " + quoted(file) + ": cannot create folder " +
                               quoted(file.parent_path()) + ": " + ec.message());
    }
  }

  struct Choice {
    const char* fourcc;
    const char* ext;
    bool even;  // the encoder needs an even width and height (4:2:0 chroma)
    int api;    // MP4 through FFmpeg only (deterministic); the last resort through any backend
  };
  std::vector<Choice> choices{{"avc1", ".mp4", true, cv::CAP_FFMPEG},
                              {"mp4v", ".mp4", true, cv::CAP_FFMPEG},
                              {"MJPG", ".avi", false, cv::CAP_ANY}};
  const auto first = std::find_if(choices.begin(), choices.end(),
                                  [&](const Choice& c) { return first_choice == c.fourcc; });
  if (first == choices.end()) {
    throw std::invalid_argument("video " + quoted(file) + ": unknown codec '" + first_choice +
                                "' (avc1, mp4v, MJPG)");
  }
  std::rotate(choices.begin(), first, first + 1);  // the first choice, then the others in order
  std::string tried;
  for (const Choice& c : choices) {
    fs::path p = file;
    p.replace_extension(c.ext);
    const int ew = c.even ? width + (width & 1) : width;
    const int eh = c.even ? height + (height & 1) : height;
    std::error_code ec;
    const bool existed = fs::exists(fs::symlink_status(p, ec));
    std::string reason =
        c.api == cv::CAP_FFMPEG ? "FFmpeg did not open it" : "no backend opened it";
    bool ok = false;
    try {
      ok = m.writer.open(p.string(), c.api, fourcc_of(c.fourcc), fps, cv::Size(ew, eh), true) &&
           m.writer.isOpened();
    } catch (const cv::Exception& e) {
      reason = e.what();
    }
    if (ok) {
      m.path = p;
      m.fourcc = c.fourcc;
      m.enc_width = ew;
      m.enc_height = eh;
      try {
        m.backend = m.writer.getBackendName();
      } catch (const cv::Exception&) {
        m.backend = "unknown";
      }
      if (ew != width || eh != height) m.padded = cv::Mat::zeros(eh, ew, CV_8UC3);
      if (!tried.empty()) m.warn(tried + "; using " + c.fourcc + " in " + p.string());
      return;
    }
    m.writer.release();
    // A failed attempt may leave an empty file behind; remove that, never anything else.
    if (fs::is_regular_file(fs::symlink_status(p, ec)) && (!existed || fs::file_size(p, ec) == 0)) {
      fs::remove(p, ec);
    }
    tried += std::string(tried.empty() ? "" : "; ") + c.fourcc + " in " + c.ext + " failed (" +
             reason + ")";
  }
  throw std::runtime_error("cannot open video " + quoted(file) + ": " + tried);
}

VideoFile::~VideoFile() {
  if (!impl_ || impl_->closed) return;
  try {
    impl_->writer.release();
  } catch (...) {  // a destructor never throws
  }
}

VideoFile::VideoFile(VideoFile&&) noexcept = default;
VideoFile& VideoFile::operator=(VideoFile&&) noexcept = default;

void VideoFile::write(const BgrImage& frame) {
  Impl& m = *impl_;
  if (m.closed)
    throw std::runtime_error("cannot write to video " + quoted(m.path) + ": it is closed");
  const std::string problem = frame_problem(frame, m.width, m.height);
  if (!problem.empty()) {
    throw std::runtime_error("cannot write frame " + std::to_string(m.frames) + " to video " +
                             quoted(m.path) + ": " + problem);
  }
  try {
    if (m.padded.empty()) {
      m.writer.write(as_mat(frame));
    } else {
      as_mat(frame).copyTo(m.padded(cv::Rect(0, 0, m.width, m.height)));
      m.writer.write(m.padded);
    }
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write frame " + std::to_string(m.frames) + " to video " +
                             quoted(m.path) + ": " + e.what());
  }
  ++m.frames;
}

void VideoFile::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  try {
    m.writer.release();
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot finish video " + quoted(m.path) + ": " + e.what());
  }
  if (m.frames == 0) {
    m.warn("no frames written to " + m.path.string() + ": not verified");
    return;
  }
  cv::VideoCapture cap;
  std::string reason = "no backend opened it";
  try {
    cap.open(m.path.string());
  } catch (const cv::Exception& e) {
    reason = e.what();
  }
  if (!cap.isOpened()) {
    throw std::runtime_error("video " + quoted(m.path) + " does not re-open after writing " +
                             std::to_string(m.frames) + " frames: " + reason);
  }
  const double count = cap.get(cv::CAP_PROP_FRAME_COUNT);
  const auto n = static_cast<std::int64_t>(std::llround(count));
  if (!(count > 0.0) || std::llabs(n - m.frames) > 1) {
    m.warn(m.path.string() + " reports " + std::to_string(n) + " frames, " +
           std::to_string(m.frames) + " were written");
  }
  const int rw = static_cast<int>(std::lround(cap.get(cv::CAP_PROP_FRAME_WIDTH)));
  const int rh = static_cast<int>(std::lround(cap.get(cv::CAP_PROP_FRAME_HEIGHT)));
  if (rw != m.enc_width || rh != m.enc_height) {
    m.warn(m.path.string() + " reports frame size " + size_string(rw, rh) + ", " +
           size_string(m.enc_width, m.enc_height) + " was written");
  }
}

std::int64_t VideoFile::frames() const { return impl_->frames; }
const fs::path& VideoFile::path() const { return impl_->path; }
std::string VideoFile::codec() const { return impl_->fourcc; }
std::string VideoFile::backend() const { return impl_->backend; }
int VideoFile::width() const { return impl_->width; }
int VideoFile::height() const { return impl_->height; }
int VideoFile::encoded_width() const { return impl_->enc_width; }
int VideoFile::encoded_height() const { return impl_->enc_height; }
double VideoFile::fps() const { return impl_->fps; }
const std::string& VideoFile::warning() const { return impl_->warning; }
bool VideoFile::closed() const { return impl_->closed; }

std::int64_t count_video_frames(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw std::runtime_error("cannot open video " + quoted(file) + ": no such file");
  cv::VideoCapture cap;
  std::string reason = "no backend opened it";
  try {
    cap.open(file.string());
  } catch (const cv::Exception& e) {
    reason = e.what();
  }
  if (!cap.isOpened())
    throw std::runtime_error("cannot open video " + quoted(file) + ": " + reason);
  std::int64_t n = 0;
  cv::Mat frame;
  try {
    while (cap.read(frame)) ++n;
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot read video " + quoted(file) + " after " + std::to_string(n) +
                             " frames: " + e.what());
  }
  return n;
}

// ---------------------------------------------------------------------------------------------
// Mosaic

void mosaic(const std::vector<const BgrImage*>& tiles, BgrImage& out) {
  if (tiles.empty()) throw std::invalid_argument("mosaic: no tiles");
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    if (tiles[i] == nullptr)
      throw std::invalid_argument("mosaic: tile " + std::to_string(i) + " is null");
  }
  const int tw = tiles[0]->width;
  const int th = tiles[0]->height;
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const std::string problem = frame_problem(*tiles[i], i == 0 ? 0 : tw, th);
    if (!problem.empty())
      throw std::invalid_argument("mosaic: tile " + std::to_string(i) + ": " + problem);
  }
  const int n = static_cast<int>(tiles.size());
  int cols = 1;
  while (cols * cols < n) ++cols;  // ceil(sqrt(n)), exactly
  const int rows = (n + cols - 1) / cols;
  out.width = cols * tw;
  out.height = rows * th;
  out.pixels.assign(out.value_count(), 0);
  const std::size_t tile_row = static_cast<std::size_t>(tw) * 3;
  const std::size_t out_row = static_cast<std::size_t>(out.width) * 3;
  for (int i = 0; i < n; ++i) {
    const std::uint8_t* src = tiles[static_cast<std::size_t>(i)]->pixels.data();
    std::uint8_t* dst = out.pixels.data() + static_cast<std::size_t>(i / cols) * th * out_row +
                        static_cast<std::size_t>(i % cols) * tile_row;
    for (int y = 0; y < th; ++y) {
      std::copy(src, src + tile_row, dst);
      src += tile_row;
      dst += out_row;
    }
  }
}

}  // namespace covsim
