#include "app/frames.hpp"

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include "io/heatmap.hpp"
#include "io/mesh_loader.hpp"
#include "io/video.hpp"
#include "render/renderer.hpp"

namespace covsim {

namespace {

// A colour per robot, distinct for the first ten (the tab10 palette), cycling after.
Eigen::Vector3f robot_colour(std::size_t i) {
  static const float kPalette[10][3] = {
      {0.12f, 0.47f, 0.71f}, {0.84f, 0.15f, 0.16f}, {0.17f, 0.63f, 0.17f}, {1.00f, 0.50f, 0.05f},
      {0.58f, 0.40f, 0.74f}, {0.55f, 0.34f, 0.29f}, {0.89f, 0.47f, 0.76f}, {0.50f, 0.50f, 0.50f},
      {0.74f, 0.74f, 0.13f}, {0.09f, 0.75f, 0.81f}};
  const float* c = kPalette[i % 10];
  return {c[0], c[1], c[2]};
}

RenderOptions render_options(const Scene& s, std::optional<int> device) {
  RenderOptions o;
  o.device = device;
  o.robot_mesh = load_mesh(s.robot_mesh);
  o.obstacle_mesh = load_mesh(s.render.obstacle_mesh);
  o.camera = s.render.camera;
  o.overview_width = s.render.overview_width;
  o.overview_height = s.render.overview_height;
  return o;
}

// Encodes video frames on a second thread, so that H.264 runs beside the simulation instead
// of after it. Frames are copied in; at most `capacity` wait, then push() blocks. An error
// of the encoder comes back from the next push() or from finish().
class EncoderQueue {
 public:
  explicit EncoderQueue(std::size_t capacity) : capacity_(capacity), worker_([this] { run(); }) {}
  ~EncoderQueue() {
    try {
      finish();
    } catch (...) {  // an error already reported through finish(), or being unwound
    }
  }
  EncoderQueue(const EncoderQueue&) = delete;
  EncoderQueue& operator=(const EncoderQueue&) = delete;

  void push(VideoFile& video, const BgrImage& frame) {
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [this] { return jobs_.size() < capacity_ || error_; });
    if (error_) std::rethrow_exception(error_);
    jobs_.push_back({&video, frame});
    ready_.notify_one();
  }

  /// Waits until every frame is written and stops the thread.
  void finish() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    ready_.notify_one();
    if (worker_.joinable()) worker_.join();
    if (error_) {
      std::exception_ptr e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
  }

 private:
  struct Job {
    VideoFile* video;
    BgrImage frame;
  };

  void run() {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return !jobs_.empty() || done_; });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      space_.notify_one();
      try {
        job.video->write(job.frame);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        jobs_.clear();
        space_.notify_all();
        return;
      }
    }
  }

  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<Job> jobs_;
  bool done_ = false;
  std::exception_ptr error_;
  std::thread worker_;  // last: starts once the members it uses exist
};

}  // namespace

struct FrameRecorder::Impl {
  const Scene& scene;
  Renderer renderer;
  double period;
  std::int64_t next = 0;  ///< index of the next frame; its time is next * period
  RenderScene frame;
  BgrImage global_map;
  std::vector<BgrImage> own_maps;
  BgrImage overview_image;
  std::vector<BgrImage> cameras;
  DepthImage depth;
  BgrImage robots_mosaic;
  std::optional<PngSequence> overview_png;
  std::vector<PngSequence> camera_png;
  std::optional<VideoFile> overview_video, robots_video;
  // One encoder thread per video, declared after the videos: they stop before those close.
  std::optional<EncoderQueue> overview_encoder, robots_encoder;
  std::filesystem::path dir;

  Impl(const Scene& s, const std::filesystem::path& d, std::optional<int> device)
      : scene(s), renderer(render_options(s, device)), period(1.0 / s.render.rate), dir(d) {
    const std::size_t n = s.robots.size();
    frame.domain = s.domain;
    frame.obstacles = s.obstacles;
    frame.sensing = s.sensing;
    for (std::size_t i = 0; i < n; ++i) frame.robot_colours.push_back(robot_colour(i));
    cameras.resize(n);
    const double fps = s.render.rate;  // one frame per simulated frame period: real-time playback
    if (s.render.overview && s.render.png) overview_png.emplace(d / "frames" / "overview");
    if (s.render.robots && s.render.png) {
      for (std::size_t i = 0; i < n; ++i)
        camera_png.emplace_back(d / "frames" / ("robot_" + std::to_string(i)));
    }
    if (s.render.video) {
      std::filesystem::create_directories(d / "video");
      if (s.render.overview) {
        overview_video.emplace(d / "video" / "overview.mp4", s.render.overview_width,
                               s.render.overview_height, fps, s.render.codec);
      }
      if (s.render.robots) {
        // The mosaic's size, from a mosaic of blank tiles.
        BgrImage blank{s.render.camera.width, s.render.camera.height, {}};
        blank.pixels.assign(blank.value_count(), 0);
        mosaic(std::vector<const BgrImage*>(n, &blank), robots_mosaic);
        robots_video.emplace(d / "video" / "robots.mp4", robots_mosaic.width, robots_mosaic.height,
                             fps, s.render.codec);
      }
      if (overview_video) overview_encoder.emplace(8);
      if (robots_video) robots_encoder.emplace(8);
    }
  }
};

FrameRecorder::FrameRecorder(const Scene& scene, const std::filesystem::path& dir,
                             std::optional<int> device)
    : impl_(std::make_unique<Impl>(scene, dir, device)) {}

FrameRecorder::~FrameRecorder() = default;

bool FrameRecorder::maybe_capture(const StepRecord& rec) {
  if (rec.t_end + 1e-9 < static_cast<double>(impl_->next) * impl_->period) return false;
  capture(rec);
  ++impl_->next;
  return true;
}

void FrameRecorder::capture(const StepRecord& rec) {
  Impl& m = *impl_;
  const Scene& s = m.scene;
  m.frame.robots = rec.poses;
  m.frame.waypoints.clear();
  for (const auto& w : rec.waypoints) {
    if (w) m.frame.waypoints.push_back(*w);
  }
  // The cameras see plain ground, or with tint_ground each robot's own coverage map; the
  // overview shows the global map.
  m.frame.overview_ground = nullptr;
  m.frame.robot_ground.clear();
  if (s.render.tint_ground) {
    m.own_maps.resize(rec.team->size());
    m.frame.robot_ground.resize(rec.team->size());
    for (std::size_t i = 0; i < rec.team->size(); ++i) {
      const CoverageMap& own = rec.team->own_map(i);
      m.own_maps[i] = heatmap_bgr(own.grid(), own.to_dense(), own.mask(), own.c_star());
      m.frame.robot_ground[i] = &m.own_maps[i];
    }
  }
  if (s.render.robots) {
    std::vector<const BgrImage*> tiles;
    for (std::size_t i = 0; i < m.cameras.size(); ++i) {
      m.renderer.robot_camera(m.frame, i, m.cameras[i], s.render.depth ? &m.depth : nullptr);
      if (!m.camera_png.empty()) m.camera_png[i].write(m.cameras[i]);
      if (s.render.depth) {
        const std::filesystem::path d =
            m.dir / "frames" / ("robot_" + std::to_string(i) + "_depth");
        std::filesystem::create_directories(d);
        char name[32];
        std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(m.next));
        write_depth_png(d / name, m.depth);
      }
      tiles.push_back(&m.cameras[i]);
    }
    if (m.robots_video) {
      mosaic(tiles, m.robots_mosaic);
      m.robots_encoder->push(*m.robots_video, m.robots_mosaic);
    }
  }
  if (s.render.overview) {
    const CoverageMap& g = rec.team->global_map();
    m.global_map = heatmap_bgr(g.grid(), g.values(), g.mask(), g.c_star());
    m.frame.overview_ground = &m.global_map;
    m.renderer.overview(m.frame, m.overview_image);
    if (m.overview_png) m.overview_png->write(m.overview_image);
    if (m.overview_video) m.overview_encoder->push(*m.overview_video, m.overview_image);
  }
}

void FrameRecorder::close() {
  Impl& m = *impl_;
  if (m.overview_encoder) m.overview_encoder->finish();
  if (m.robots_encoder) m.robots_encoder->finish();
  for (VideoFile* v : {m.overview_video ? &*m.overview_video : nullptr,
                       m.robots_video ? &*m.robots_video : nullptr}) {
    if (v == nullptr) continue;
    v->close();
    if (!v->warning().empty())
      warnings_.push_back(v->path().filename().string() + ": " + v->warning());
  }
}

std::string FrameRecorder::device_line() const {
  return impl_->renderer.device() + ", GL_RENDERER " + impl_->renderer.gl_renderer();
}

JsonObject FrameRecorder::summary() const {
  const Impl& m = *impl_;
  JsonObject r;
  r.add("device", m.renderer.device());
  r.add("gl_renderer", m.renderer.gl_renderer());
  r.add("rate", m.scene.render.rate);
  r.add("frames", m.next);
  if (m.overview_video) {
    r.add("overview_video", m.overview_video->path().filename().string());
    r.add("overview_video_frames", m.overview_video->frames());
    r.add("codec", m.overview_video->codec());
  }
  if (m.robots_video) {
    r.add("robots_video", m.robots_video->path().filename().string());
    r.add("robots_video_frames", m.robots_video->frames());
    r.add("codec", m.robots_video->codec());
  }
  if (m.overview_png) r.add("overview_png_frames", m.overview_png->frames());
  if (!m.camera_png.empty()) r.add("robot_png_frames", m.camera_png.front().frames());
  return r;
}

}  // namespace covsim
