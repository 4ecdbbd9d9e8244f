#include "covsim/app/frames.hpp"

#include <cstdio>
#include <stdexcept>

#include "covsim/app/render_options.hpp"
#include "covsim/io/camera_info.hpp"
#include "covsim/io/depth_preview.hpp"
#include "covsim/io/frame_index.hpp"
#include "covsim/io/frame_panels.hpp"
#include "covsim/io/heatmap.hpp"
#include "covsim/io/png.hpp"
#include "covsim/io/video.hpp"
#include "covsim/render/camera_math.hpp"
#include "covsim/render/renderer.hpp"

namespace covsim {

namespace {

std::string time_caption(const StepRecord& rec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "t = %.1f s", rec.t_end);
  return buf;
}

}  // namespace

struct FrameRecorder::Impl {
  const Scene& scene;
  std::shared_ptr<Renderer> renderer;
  double period;
  std::int64_t next = 0;  ///< index of the next frame; its time is next * period
  RenderScene frame;
  BgrImage global_map;
  std::vector<BgrImage> own_maps;
  BgrImage overview_image;
  std::vector<BgrImage> cameras;
  DepthImage depth;
  BgrImage robots_mosaic;
  BgrImage overview_frame;  ///< the render with its decorations
  MosaicText mosaic_text;
  OverviewText overview_text;
  std::vector<BgrImage> depth_views;  ///< colour-mapped depth, one per robot
  BgrImage depth_mosaic;
  MosaicText depth_text;
  std::optional<PngSequence> overview_png;
  std::vector<PngSequence> camera_png, depth_preview_png;
  std::optional<VideoFile> overview_video, robots_video, depth_video;
  std::optional<FrameIndex> index;
  std::filesystem::path dir;

  Impl(const Scene& s, const std::filesystem::path& d, std::shared_ptr<Renderer> r)
      : scene(s), renderer(std::move(r)), period(1.0 / s.render.rate), dir(d) {
    const std::size_t n = s.robots.size();
    for (std::size_t i = 0; i < n; ++i) {
      mosaic_text.labels.push_back("robot " + std::to_string(i));
      mosaic_text.colours.push_back(robot_colour(i));
      overview_text.robot_labels.push_back(std::to_string(i));
    }
    mosaic_text.legend = {"sky: beyond the far plane", "dark ground: outside D",
                          s.render.tint_ground ? "ground: the robot's own Q" : "ground: D",
                          "line on the ground: R"};
    overview_text.c_star = s.coverage.c_star;
    if (s.render.tint_ground) mosaic_text.colour_bar_c_star = s.coverage.c_star;
    depth_text = mosaic_text;
    depth_text.colour_bar_c_star = 0.0;
    depth_text.legend = {"depth along the optical axis", "black: no return"};
    cameras.resize(n);
    const bool with_depth = s.render.robots && s.render.depth;
    if (with_depth) depth_views.resize(n);
    const double fps = s.render.rate * s.render.playback_speed;
    if (s.render.overview && s.render.png) overview_png.emplace(d / "frames" / "overview");
    if (s.render.robots && s.render.png) {
      for (std::size_t i = 0; i < n; ++i) {
        camera_png.emplace_back(d / "frames" / ("robot_" + std::to_string(i)));
        if (with_depth)
          depth_preview_png.emplace_back(d / "frames" /
                                         ("robot_" + std::to_string(i) + "_depth_preview"));
      }
    }
    if (s.render.robots) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::string name = "robot_" + std::to_string(i);
        write_camera_info(d / "frames" / name / "camera_info.yaml", name, s.render.camera,
                          s.sensing.alpha, camera_far_plane(s.domain, s.sensing.R));
      }
    }
    if (s.render.video) {
      std::filesystem::create_directories(d / "video");
      if (s.render.overview) {
        overview_video.emplace(
            d / "video" / "overview.mp4",
            s.render.overview_width + overview_panel_width(s.render.overview_height),
            s.render.overview_height, fps, s.render.codec);
      }
      if (s.render.robots) {
        const MosaicLayout l = mosaic_layout(n, s.render.camera.width, s.render.camera.height);
        robots_video.emplace(d / "video" / "robots.mp4", l.width, l.height, fps, s.render.codec);
      }
      if (with_depth) {
        const MosaicLayout l =
            mosaic_layout(n, s.render.camera.width, s.render.camera.height + kDepthLegendHeight);
        depth_video.emplace(d / "video" / "depth.mp4", l.width, l.height, fps, s.render.codec);
      }
    }
    if (s.render.robots && (s.render.png || s.render.video || with_depth)) {
      index.emplace(d / "frames" / "index.csv");
    }
  }
};

FrameRecorder::FrameRecorder(const Scene& scene, const std::filesystem::path& dir,
                             std::shared_ptr<Renderer> renderer)
    : impl_(std::make_unique<Impl>(scene, dir, std::move(renderer))) {
  if (!impl_->renderer) throw std::logic_error("frames without a renderer");
}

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
  m.frame = render_scene(s, rec.poses, rec.waypoints);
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
    const bool depth = !m.depth_views.empty();
    for (std::size_t i = 0; i < m.cameras.size(); ++i) {
      m.renderer->robot_camera(m.frame, i, m.cameras[i], depth ? &m.depth : nullptr);
      if (!m.camera_png.empty()) m.camera_png[i].write(m.cameras[i]);
      if (depth) {
        const std::filesystem::path file = m.dir / "frames" / robot_depth_file(i, m.next);
        std::filesystem::create_directories(file.parent_path());
        write_depth_png(file, m.depth);
        // Twice the sensing range: the footprint's depths take the lower half of the colours.
        depth_preview(m.depth, 2.0 * s.sensing.R, m.depth_views[i]);
        if (!m.depth_preview_png.empty()) m.depth_preview_png[i].write(m.depth_views[i]);
      }
      if (m.index) {
        m.index->row(
            {m.next, rec.t_end, static_cast<int>(i), rec.poses[i],
             robot_frame_file(i, m.next, !m.camera_png.empty(), m.robots_video.has_value()),
             depth ? robot_depth_file(i, m.next) : std::string()});
      }
      tiles.push_back(&m.cameras[i]);
    }
    if (m.robots_video) {
      m.mosaic_text.caption = time_caption(rec);
      labelled_mosaic(tiles, m.mosaic_text, m.robots_mosaic);
      m.robots_video->write(m.robots_mosaic);
    }
    if (m.depth_video) {
      std::vector<const BgrImage*> views;
      for (const BgrImage& v : m.depth_views) views.push_back(&v);
      m.depth_text.caption = time_caption(rec);
      labelled_mosaic(views, m.depth_text, m.depth_mosaic);
      m.depth_video->write(m.depth_mosaic);
    }
  }
  if (s.render.overview) {
    const CoverageMap& g = rec.team->global_map();
    m.global_map = heatmap_bgr(g.grid(), g.values(), g.mask(), g.c_star());
    m.frame.overview_ground = &m.global_map;
    m.renderer->overview(m.frame, m.overview_image);
    const render::OverviewWindow win =
        render::overview_window(s.domain, m.overview_image.width, m.overview_image.height);
    OverviewText& ot = m.overview_text;
    ot.t = rec.t_end;
    ot.E = rec.E;
    ot.metres_per_pixel = win.metres_per_pixel;
    ot.footprint_line_width =
        render::overview_line_width(m.overview_image.width, m.overview_image.height);
    ot.robots.clear();
    for (const Pose& p : rec.poses) {
      ot.robots.emplace_back((p.x - win.left()) / win.metres_per_pixel,
                             (win.top() - p.y) / win.metres_per_pixel);
    }
    decorate_overview(m.overview_image, ot, m.overview_frame);
    if (m.overview_png) m.overview_png->write(m.overview_frame);
    if (m.overview_video) m.overview_video->write(m.overview_frame);
  }
}

void FrameRecorder::close() {
  Impl& m = *impl_;
  if (m.index) m.index->close();
  for (VideoFile* v :
       {m.overview_video ? &*m.overview_video : nullptr,
        m.robots_video ? &*m.robots_video : nullptr, m.depth_video ? &*m.depth_video : nullptr}) {
    if (v == nullptr) continue;
    v->close();
    if (!v->warning().empty())
      warnings_.push_back(v->path().filename().string() + ": " + v->warning());
  }
}

std::string FrameRecorder::device_line() const {
  return impl_->renderer->device() + ", GL_RENDERER " + impl_->renderer->gl_renderer();
}

JsonObject FrameRecorder::summary() const {
  const Impl& m = *impl_;
  JsonObject r;
  r.add("device", m.renderer->device());
  r.add("gl_renderer", m.renderer->gl_renderer());
  r.add("samples", m.renderer->samples());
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
  if (m.depth_video) {
    r.add("depth_video", m.depth_video->path().filename().string());
    r.add("depth_video_frames", m.depth_video->frames());
  }
  if (m.index) r.add("frame_index", "frames/index.csv");
  r.add("playback_speed", m.scene.render.playback_speed);
  if (m.overview_png) r.add("overview_png_frames", m.overview_png->frames());
  if (!m.camera_png.empty()) r.add("robot_png_frames", m.camera_png.front().frames());
  return r;
}

}  // namespace covsim
