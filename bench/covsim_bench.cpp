// covsim-bench: throughput of the footprint pass and real-time factor of whole runs.
//   build/release/covsim-bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "covsim/app/run.hpp"
#include "covsim/app/simulation.hpp"
#include "covsim/core/team.hpp"
#include "covsim/io/frame_panels.hpp"
#include "covsim/io/mesh_loader.hpp"
#include "covsim/io/scene.hpp"
#include "covsim/io/video.hpp"
#include "covsim/render/renderer.hpp"
#include "covsim/world/bullet_world.hpp"
#include "covsim/world/kinematic_world.hpp"

namespace covsim {
namespace {

std::string paper_scene() { return std::string(COVSIM_SOURCE_DIR) + "/scenes/panagou2015.yaml"; }

// The paper's 5 robots at grid 0.05. The time step is so small that no cell reaches C*:
// every visited cell is evaluated (the worst case; real runs skip covered groups).
struct PaperTeam {
  CoverageTeam team{make_grid(Domain{0, 0, 25, 25}, 0.05),
                    {Obstacle{{11, 15}, 1, 1}, Obstacle{{15, 5}, 1, 1}},
                    5,
                    SensingParams{6.0, kPi / 6.0},
                    CoverageParams{0.7, 0.3, 1.0},
                    LawMap::own};
  std::vector<Pose> poses{{5, 5, 0.3}, {20, 4, 2.0}, {12, 11, -1.0}, {4, 20, -0.5}, {20, 20, 3.0}};
  std::int64_t evaluated = 0, steps = 0;

  void count_and_turn() {
    for (std::size_t i = 0; i < poses.size(); ++i) {
      evaluated += team.sums(i).cells_evaluated;
      poses[i].theta =
          wrap_angle(poses[i].theta + 0.003 * static_cast<double>(i + 1));  // no repeats
    }
    ++steps;
  }
  void report(benchmark::State& state) const {
    state.SetItemsProcessed(evaluated);
    state.counters["cells_per_step"] =
        static_cast<double>(evaluated) / static_cast<double>(std::max<std::int64_t>(1, steps));
  }
};

// Footprint cell evaluations per second: S, its gradient, the law's sums, and the update of
// each robot's own map Q_i (with its e_i, e^_i sums) and of the global map Q (with E), on 1
// or 2 threads.
void BM_FootprintCells(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  PaperTeam t;
  for (auto _ : state) {
    t.team.step(t.poses, 1e-6, threads);
    t.count_and_turn();
  }
  t.report(state);
}
BENCHMARK(BM_FootprintCells)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// BM_FootprintCells on 1 thread with one build of the per-cell loop: 1 = sixteen AVX-512 lanes,
// 2 = eight AVX2 lanes, 3 = eight SSE2 lanes (core::FootprintKernel; all give the same bits).
void BM_FootprintCellsKernel(benchmark::State& state) {
  const auto kernel = static_cast<FootprintKernel>(state.range(0));
  if (!select_footprint_kernel(kernel)) {
    state.SkipWithError("this CPU lacks that build");
    return;
  }
  PaperTeam t;
  for (auto _ : state) {
    t.team.step(t.poses, 1e-6, 1);
    t.count_and_turn();
  }
  t.report(state);
  select_footprint_kernel(FootprintKernel::best);
}
BENCHMARK(BM_FootprintCellsKernel)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->ArgName("kernel")
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// A child process that keeps one core busy for as long as this object lives: the other runs
// of a sweep that share the machine with this one.
class BusyProcess {
 public:
  BusyProcess() : parent_(::getpid()), pid_(::fork()) {
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ > 0) return;
    // Dies with the bench even if the bench is killed before it can kill the child.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent_) ::_exit(0);
    for (volatile std::uint64_t spin = 0;; spin = spin + 1) {
    }
  }
  ~BusyProcess() {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  BusyProcess(const BusyProcess&) = delete;
  BusyProcess& operator=(const BusyProcess&) = delete;

 private:
  pid_t parent_;
  pid_t pid_;
};

// BM_FootprintCells beside a process that keeps one core busy: on a machine shared by
// several runs, a thread of the team may wait for its core while the others want its work.
void BM_FootprintCellsBusy(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  PaperTeam t;
  const BusyProcess busy;
  for (auto _ : state) {
    t.team.step(t.poses, 1e-6, threads);
    t.count_and_turn();
  }
  t.report(state);
}
BENCHMARK(BM_FootprintCellsBusy)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

std::string obstacle_course() {
  return std::string(COVSIM_SOURCE_DIR) + "/scenes/obstacle_course.yaml";
}

// The footprint pass on scenes/obstacle_course.yaml's six robots and eight cylinders, blind,
// with occlusion (sensing.occlusion and occluded_by_robots: the visible runs of each row) and
// blind with the audit's seen map, stepped in turn on the same poses (the start placement, each
// robot turning a full circle in 126 steps), 1 thread, dt so small that nothing is covered. The
// iteration's time is the three passes'; the counters give each one's CPU time per step (the
// thread's own, so that other processes on the machine do not weigh on one pass more than on
// another) and the ratios.
void BM_FootprintCellsOcclusion(benchmark::State& state) {
  const Scene s = load_scene(obstacle_course());
  const Grid g = make_grid(s.domain, s.grid_resolution);
  const OcclusionParams op{true, s.profile.body_radius, s.render.camera.mount_x};
  const std::size_t n = s.robots.size();
  CoverageTeam blind(g, s.obstacles, n, s.sensing, s.coverage, s.law_map);
  CoverageTeam occluded(g, s.obstacles, n, s.sensing, s.coverage, s.law_map);
  occluded.set_occlusion(s.obstacles, op, OcclusionUse::footprint);
  CoverageTeam audited(g, s.obstacles, n, s.sensing, s.coverage, s.law_map);
  audited.set_occlusion(s.obstacles, op, OcclusionUse::audit);
  std::vector<Pose> poses = s.robots;
  double t_blind = 0.0, t_occluded = 0.0, t_audit = 0.0;
  std::int64_t cells_blind = 0, cells_occluded = 0, steps = 0;
  const auto cpu_s = [] {
    timespec t{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  const auto timed = [&](CoverageTeam& team, const std::vector<Pose>& q, double& acc) {
    const double t0 = cpu_s();
    team.step(q, 1e-6, 1);
    acc += cpu_s() - t0;
  };
  for (auto _ : state) {
    timed(blind, poses, t_blind);
    timed(occluded, poses, t_occluded);
    timed(audited, poses, t_audit);
    for (std::size_t i = 0; i < n; ++i) {
      cells_blind += blind.sums(i).cells_visited;
      cells_occluded += occluded.sums(i).cells_visited;
      poses[i].theta = wrap_angle(poses[i].theta + 0.05);
    }
    ++steps;
  }
  const double per = 1e6 / static_cast<double>(std::max<std::int64_t>(1, steps));
  state.counters["blind_us"] = t_blind * per;
  state.counters["occluded_us"] = t_occluded * per;
  state.counters["audit_us"] = t_audit * per;
  state.counters["occluded_ratio"] = t_occluded / t_blind;
  state.counters["audit_ratio"] = t_audit / t_blind;
  state.counters["cells_seen"] = static_cast<double>(cells_occluded) /
                                 static_cast<double>(std::max<std::int64_t>(1, cells_blind));
}
BENCHMARK(BM_FootprintCellsOcclusion)->Unit(benchmark::kMicrosecond)->UseRealTime();

// scenes/obstacle_course.yaml run blind until covered (E <= 0.1 %, as `covsim run` stops),
// with the audit's seen map beside it: the fraction of D that the blind global map calls
// covered (Q >= C*) but that no camera saw, at the end and at 100 s. Arg: 1 = the cameras'
// view is blocked by the other robots too.
void BM_OcclusionAudit(benchmark::State& state) {
  const bool robots = state.range(0) != 0;
  const Scene scene =
      load_scene(obstacle_course(), {{"sensing.occluded_by_robots", robots ? "true" : "false"}});
  double at_100 = 0.0, at_end = 0.0, E = 0.0, sim_s = 0.0;
  for (auto _ : state) {
    Simulation sim(scene, 1);
    sim.audit_occlusion();
    while (sim.time() < scene.duration - 1e-9 && sim.global_error() > scene.covered_threshold) {
      sim.step();
      if (sim.steps() == static_cast<std::int64_t>(std::lround(100.0 / scene.dt)))
        at_100 = sim.team().unseen_covered_fraction();
    }
    at_end = sim.team().unseen_covered_fraction();
    E = sim.global_error();
    sim_s = sim.time();
  }
  state.counters["unseen_covered_at_100s"] = at_100;
  state.counters["unseen_covered_at_end"] = at_end;
  state.counters["E_end"] = E;
  state.counters["sim_s"] = sim_s;
}
BENCHMARK(BM_OcclusionAudit)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("robots")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// The paper scene with the supervisor, no file output: simulated seconds per wall second, in
// the Bullet world (kinematic = 0) or the kinematic one (1). span = 0 runs until E <= 1 %
// (as `covsim run` does); span = 200 runs exactly the first 200 s, where E is still above
// 1 % in both worlds, so that the two worlds simulate the same span: their ratio is the cost
// of the physics. ideal = 1 runs the paper's instant unicycle (robots.profile: ideal) instead
// of the default driven profile: with span 200 the three rows give the cost of driven
// dynamics against the kinematic world and against imposed velocities.
void BM_PaperRun(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const bool kinematic = state.range(1) != 0;
  const std::int64_t span = state.range(2);
  std::vector<Override> overrides{{"world", kinematic ? "kinematic" : "bullet"}};
  if (state.range(3) != 0) overrides.push_back({"robots.profile", "ideal"});
  if (span > 0) overrides.push_back({"time.duration", std::to_string(span)});
  const Scene scene = load_scene(paper_scene(), overrides);
  double sim_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    Simulation sim(scene, threads);
    const auto t0 = std::chrono::steady_clock::now();
    while (sim.time() < scene.duration - 1e-9 &&
           (span > 0 || sim.global_error() > scene.covered_threshold)) {
      sim.step();
    }
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim_s += sim.time();
    benchmark::DoNotOptimize(sim.global_error());
  }
  state.counters["real_time_factor"] = sim_s / wall_s;
  state.counters["sim_s"] = sim_s / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PaperRun)
    ->Args({1, 1, 0, 0})
    ->Args({1, 0, 0, 0})
    ->Args({2, 1, 0, 0})
    ->Args({2, 0, 0, 0})
    ->Args({1, 1, 200, 0})
    ->Args({1, 0, 200, 0})
    ->Args({1, 0, 200, 1})
    ->ArgNames({"threads", "kinematic", "span", "ideal"})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// The physical world alone: N robots at the paper's density (125 m^2 each) among N/2.5
// cylinders, driven with fixed commands; one iteration = 1 s simulated (100 control steps at
// 240 Hz substeps) plus each step's batch of 16 rear rays per robot. Arg 1: 0 = Bullet,
// 1 = kinematic.
void BM_WorldSecond(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool kinematic = state.range(1) != 0;
  const double side = std::sqrt(125.0 * n);
  const int per_row = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double pitch = side / per_row;
  std::vector<Pose> poses;
  std::vector<Obstacle> obstacles;
  for (int i = 0; i < n; ++i) {
    const double x = (i % per_row + 0.5) * pitch, y = (i / per_row + 0.5) * pitch;
    poses.push_back({x, y, 0.7 * i});
    if (i % 5 < 2) obstacles.push_back({{x + 0.5 * pitch, y + 0.5 * pitch}, 1.0, 1.0});
  }
  std::unique_ptr<World> world;
  if (kinematic) {
    world = std::make_unique<KinematicWorld>(poses, 0.4, obstacles);
  } else {
    const RobotBody body{load_mesh(std::string(COVSIM_SOURCE_DIR) + "/assets/robot.obj"), 0.4, 10.0,
                         0.5, std::nullopt};
    world = std::make_unique<BulletWorld>(
        poses, body, obstacles, BulletConfig{240.0, false, Domain{0, 0, side, side}, 0.5});
  }
  std::vector<Ray> rays(static_cast<std::size_t>(n) * 16);
  std::vector<RayHit> hits;
  for (auto _ : state) {
    for (int step = 0; step < 100; ++step) {
      for (int i = 0; i < n; ++i) {
        const Pose q = world->pose(static_cast<std::size_t>(i));
        world->set_command(static_cast<std::size_t>(i), {0.3, (i % 2 ? 0.2 : -0.2)});
        for (int k = 0; k < 16; ++k) {
          const double a = q.theta + kPi - kPi / 6.0 + (kPi / 3.0) * k / 15.0;
          rays[static_cast<std::size_t>(i * 16 + k)] = {
              q.position(), {std::cos(a), std::sin(a)}, 6.0, i};
        }
      }
      world->cast_rays(rays, hits);
      world->step(0.01);
    }
    benchmark::DoNotOptimize(hits.data());
  }
  state.counters["sim_s_per_wall_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["rays_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * 100.0 * n * 16, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WorldSecond)
    ->Args({5, 0})
    ->Args({5, 1})
    ->Args({50, 0})
    ->Args({500, 0})
    ->ArgNames({"robots", "kinematic"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What a frame of the scene shows at its start, every robot in one colour.
RenderScene render_scene_of(const Scene& scene) {
  RenderScene frame;
  frame.domain = scene.domain;
  frame.robots = scene.robots;
  frame.obstacles = scene.obstacles;
  frame.sensing = scene.sensing;
  frame.robot_colours.assign(scene.robots.size(), Eigen::Vector3f(0.2f, 0.4f, 0.8f));
  return frame;
}

// Five robot cameras at 320 x 240 from the paper scene's first pose, turning, three ways in
// each iteration, so that all three meet the same machine: bare render and readback (depth 1:
// of the depth image too) at the scene's render.samples; the full path of a run, render,
// readback, labelled mosaic and VideoFile::write into a 978 x 516 video (encoded on the video's own
// thread; codec 0: H.264, 1: mp4v); and the encoder alone, writing the same mosaics, rendered
// before the timing. A way is 100 mosaics (500 camera frames, 10 s of video at 10 Hz), the video
// closed (drained, finished, verified) inside its time. Counters: camera frames/s of each way,
// full_vs_bare and full_vs_encoder (the targets: full >= 70 % of bare, or >= 90 % of the encoder
// where it is the slower), each way's CPU ms per mosaic, the video's kB per 10 s.
void BM_RobotCameras(benchmark::State& state) {
  const char* codec = state.range(0) == 1 ? "mp4v" : "avc1";
  const bool with_depth = state.range(1) != 0;
  const Scene scene = load_scene(paper_scene());
  RenderOptions opt;
  opt.robot_mesh = load_mesh(scene.robot_mesh);
  opt.obstacle_mesh = load_mesh(scene.render.obstacle_mesh);
  opt.samples = scene.render.samples;  // as a run renders them
  Renderer renderer(opt);
  RenderScene frame = render_scene_of(scene);
  std::vector<BgrImage> cams(scene.robots.size());
  DepthImage depth;
  MosaicText text;  // labelled as a run labels them
  for (std::size_t i = 0; i < cams.size(); ++i) {
    text.labels.push_back("robot " + std::to_string(i));
    text.colours.emplace_back(0.2f, 0.4f, 0.8f);
  }
  text.caption = "t = 0.0 s";
  text.legend = {"sky: beyond the far plane", "dark ground: outside D"};
  constexpr int kMosaics = 100;
  // Mosaic k: every robot turned by 0.01 k from the start, a new picture each time.
  const auto render_mosaic = [&](int k, BgrImage* out) {
    std::vector<const BgrImage*> tiles;
    for (std::size_t i = 0; i < cams.size(); ++i) {
      frame.robots[i].theta = scene.robots[i].theta + 0.01 * k;
      renderer.robot_camera(frame, i, cams[i], with_depth ? &depth : nullptr);
      tiles.push_back(&cams[i]);
    }
    if (out != nullptr) labelled_mosaic(tiles, text, *out);
  };
  std::vector<BgrImage> sequence(kMosaics);
  for (int k = 0; k < kMosaics; ++k) render_mosaic(k, &sequence[static_cast<std::size_t>(k)]);
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("covsim_bench_" + std::to_string(::getpid()) + ".mp4");
  // Wall and process CPU seconds of each way (the CPU of every thread, llvmpipe's and the
  // encoder's too): on a loaded machine the CPU per mosaic still tells the work apart.
  struct Way {
    double wall_s = 0.0, cpu_s = 0.0;
  };
  const auto timed = [](Way& way, const auto& body) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    body();
    way.cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    way.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  Way bare, full, alone;
  double bytes = 0.0;
  BgrImage robots_mosaic;
  for (auto _ : state) {
    timed(bare, [&] {
      for (int k = 0; k < kMosaics; ++k) render_mosaic(k, nullptr);
    });
    VideoFile video(file, sequence[0].width, sequence[0].height, 10.0, codec);
    timed(full, [&] {
      for (int k = 0; k < kMosaics; ++k) {
        render_mosaic(k, &robots_mosaic);
        video.write(robots_mosaic);
      }
      video.close();
    });
    bytes += static_cast<double>(std::filesystem::file_size(video.path()));
    state.SetLabel(video.codec() + " (" + video.backend() + ")");
    VideoFile encoded(file, sequence[0].width, sequence[0].height, 10.0, codec);
    timed(alone, [&] {
      for (const BgrImage& m : sequence) encoded.write(m);
      encoded.close();
    });
    std::filesystem::remove(encoded.path());
  }
  const double n = static_cast<double>(state.iterations());
  const double camera_frames = n * kMosaics * static_cast<double>(cams.size());
  state.counters["bare_fps"] = camera_frames / bare.wall_s;
  state.counters["full_fps"] = camera_frames / full.wall_s;
  state.counters["encoder_fps"] = camera_frames / alone.wall_s;
  state.counters["full_vs_bare"] = bare.wall_s / full.wall_s;
  state.counters["full_vs_encoder"] = alone.wall_s / full.wall_s;
  state.counters["bare_cpu_ms"] = 1e3 * bare.cpu_s / (n * kMosaics);
  state.counters["full_cpu_ms"] = 1e3 * full.cpu_s / (n * kMosaics);
  state.counters["encoder_cpu_ms"] = 1e3 * alone.cpu_s / (n * kMosaics);
  state.counters["video_kB_per_10s"] = bytes / n / 1000.0;
}
BENCHMARK(BM_RobotCameras)
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->ArgNames({"codec", "depth"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

// The paper scene's overview at its size (800 x 800) and render.samples, with the global map on
// the ground, one texel a cell, uploaded every frame as in a run. Frames/s counts overview frames.
void BM_Overview(benchmark::State& state) {
  const Scene scene = load_scene(paper_scene());
  RenderOptions opt;
  opt.robot_mesh = load_mesh(scene.robot_mesh);
  opt.obstacle_mesh = load_mesh(scene.render.obstacle_mesh);
  opt.overview_width = scene.render.overview_width;
  opt.overview_height = scene.render.overview_height;
  opt.samples = scene.render.samples;  // as a run renders it
  Renderer renderer(opt);
  RenderScene frame = render_scene_of(scene);
  const Grid g = make_grid(scene.domain, scene.grid_resolution);
  BgrImage ground{g.nx, g.ny, {}};
  ground.pixels.assign(ground.value_count(), 90);
  frame.overview_ground = &ground;
  BgrImage image;
  std::int64_t frames = 0;
  for (auto _ : state) {
    for (Pose& p : frame.robots) p.theta += 0.01;  // a new picture each time
    renderer.overview(frame, image);
    ++frames;
  }
  state.counters["overview_frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Overview)->Unit(benchmark::kMillisecond)->UseRealTime();

// What multisampling costs: the paper scene's five cameras at 320 x 240 (view 0: colour, 1:
// colour and depth, 2: robot_sensor's depth and ids; plain ground) or its overview (3: 500 x
// 500, 4: 800 x 400; the global map on the ground) at `samples` per pixel. Frames/s counts
// images.
void BM_RenderSamples(benchmark::State& state) {
  const int view = static_cast<int>(state.range(0));
  const Scene scene = load_scene(paper_scene());
  RenderOptions opt;
  opt.robot_mesh = load_mesh(scene.robot_mesh);
  opt.obstacle_mesh = load_mesh(scene.render.obstacle_mesh);
  opt.overview_width = view == 4 ? 800 : 500;
  opt.overview_height = view == 4 ? 400 : 500;
  opt.samples = static_cast<int>(state.range(1));
  Renderer renderer(opt);
  RenderScene frame = render_scene_of(scene);
  const Grid g = make_grid(scene.domain, scene.grid_resolution);
  BgrImage ground{g.nx, g.ny, {}};
  ground.pixels.assign(ground.value_count(), 90);
  if (view >= 3) frame.overview_ground = &ground;
  BgrImage image;
  DepthImage depth;
  IdImage ids;
  std::int64_t frames = 0;
  for (auto _ : state) {
    for (Pose& p : frame.robots) p.theta += 0.01;  // a new picture each time
    if (view >= 3) {
      renderer.overview(frame, image);
      ++frames;
      continue;
    }
    for (std::size_t i = 0; i < frame.robots.size(); ++i) {
      if (view == 2)
        renderer.robot_sensor(frame, i, depth, ids);
      else
        renderer.robot_camera(frame, i, image, view == 1 ? &depth : nullptr);
    }
    frames += static_cast<std::int64_t>(frame.robots.size());
  }
  state.SetLabel(std::to_string(renderer.samples()) + " samples");
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderSamples)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {1, 4}})
    ->ArgNames({"view", "samples"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The paper scene for 30 s as `covsim run` does it, with the overview and all 5 robot
// cameras at 10 Hz into video/overview.mp4 and video/robots.mp4 (no plots, no heatmaps);
// codec 0: H.264 (the default), 1: mp4v. Counters: the real-time factor and the two videos'
// sizes.
void BM_PaperRunRendered(benchmark::State& state) {
  const Scene scene =
      load_scene(paper_scene(), {{"time.duration", "30"},
                                 {"render.codec", state.range(0) == 1 ? "mp4v" : "avc1"},
                                 {"outputs.plots", "false"},
                                 {"outputs.robot_heatmaps", "false"},
                                 {"outputs.heatmap_times", "[]"}});
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("covsim_bench_run_" + std::to_string(::getpid()));
  double wall = 0.0, overview_bytes = 0.0, robots_bytes = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    run_scene(scene, {out, 1, true, true, std::nullopt});
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::filesystem::path videos = out / "video";
    overview_bytes += static_cast<double>(std::filesystem::file_size(videos / "overview.mp4"));
    robots_bytes += static_cast<double>(std::filesystem::file_size(videos / "robots.mp4"));
    std::filesystem::remove_all(out);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = 30.0 * n / wall;
  state.counters["overview_kB"] = overview_bytes / n / 1000.0;
  state.counters["robots_kB"] = robots_bytes / n / 1000.0;
}
BENCHMARK(BM_PaperRunRendered)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("codec")
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// Swarms at the paper's density (5 robots and 2 cylinders per 625 m^2: a square of side
// sqrt(125 N)), the obstacles those of scenes/swarm_1000.yaml repeated every 250 m, robots
// placed uncongested from the seed, safe mode: the first simulated second, where every robot
// covers and nothing is covered yet (the costliest). Each configuration runs in a child
// process, so that its peak resident memory is its own (getrusage of the child). Counters:
// wall seconds per simulated second, peak RSS, footprint cells per second, and each phase's
// wall time per step. BM_SwarmScaling then fits wall ~ N^k over the robot counts measured in
// this run, per world. Arg 0 robots (0: scenes/swarm_1000.yaml as it is, 1,000 robots in
// 250 x 250 m), arg 1 kinematic.
struct SwarmFigures {
  double wall_per_sim_s = 0.0;
  double cells_per_s = 0.0;
  double rss_mib = 0.0;
  PhaseTimes phases;  // per step
  int robots = 0, obstacles = 0;
};

std::string swarm_scene() { return std::string(COVSIM_SOURCE_DIR) + "/scenes/swarm_1000.yaml"; }

Scene swarm_at_density(int robots, bool kinematic) {
  std::vector<Override> overrides{{"world", kinematic ? "kinematic" : "bullet"},
                                  {"outputs.plots", "false"}};
  if (robots == 0) return load_scene(swarm_scene(), overrides);
  const Scene field = load_scene(swarm_scene(), {{"robots.placement.count", "1"}});
  const double period = field.domain.width();
  // A whole number of cells across.
  const double side =
      std::round(std::sqrt(125.0 * robots) / field.grid_resolution) * field.grid_resolution;
  std::string list = "[";
  for (int ty = 0; ty * period < side; ++ty) {
    for (int tx = 0; tx * period < side; ++tx) {
      for (const Obstacle& o : field.obstacles) {
        const double x = o.centre.x() + tx * period, y = o.centre.y() + ty * period;
        if (x - o.radius < 0 || y - o.radius < 0 || x + o.radius > side || y + o.radius > side)
          continue;
        list += (list.size() > 1 ? ", " : "") + std::string("{centre: [") + std::to_string(x) +
                ", " + std::to_string(y) + "], radius: " + std::to_string(o.radius) +
                ", height: " + std::to_string(o.height) + "}";
      }
    }
  }
  list += "]";
  overrides.push_back(
      {"domain.max", "[" + std::to_string(side) + ", " + std::to_string(side) + "]"});
  overrides.push_back({"robots.placement.count", std::to_string(robots)});
  overrides.push_back({"obstacles", list});
  return load_scene(swarm_scene(), overrides);
}

SwarmFigures measure_swarm(int robots, bool kinematic, double span) {
  int fd[2];
  if (::pipe(fd) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(fd[0]);
    SwarmFigures f;
    try {
      const Scene scene = swarm_at_density(robots, kinematic);
      Simulation sim(scene, 1);
      std::int64_t cells = 0;
      const auto t0 = std::chrono::steady_clock::now();
      while (sim.time() < span - 1e-9) {
        sim.step();
        for (std::size_t i = 0; i < scene.robots.size(); ++i)
          cells += sim.team().sums(i).cells_evaluated;
      }
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      f.wall_per_sim_s = wall / sim.time();
      f.cells_per_s = static_cast<double>(cells) / wall;
      const double steps = static_cast<double>(sim.steps());
      const PhaseTimes& p = sim.phase_times();
      f.phases = {p.sense / steps,   p.coverage / steps, p.supervisor / steps,
                  p.control / steps, p.world / steps,    p.measure / steps};
      f.robots = static_cast<int>(scene.robots.size());
      f.obstacles = static_cast<int>(scene.obstacles.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "BM_Swarm: %s\n", e.what());
      ::_exit(1);
    }
    const bool sent = ::write(fd[1], &f, sizeof f) == static_cast<ssize_t>(sizeof f);
    ::_exit(sent ? 0 : 1);
  }
  ::close(fd[1]);
  SwarmFigures f;
  const bool got = ::read(fd[0], &f, sizeof f) == static_cast<ssize_t>(sizeof f);
  ::close(fd[0]);
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("BM_Swarm: the child run failed");
  f.rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // kB on Linux
  return f;
}

// (robots, wall per simulated second) of each world, as measured in this run.
std::vector<std::pair<double, double>>& swarm_series(bool kinematic) {
  static std::vector<std::pair<double, double>> series[2];
  return series[kinematic ? 1 : 0];
}

void BM_Swarm(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  const bool kinematic = state.range(1) != 0;
  SwarmFigures f;
  try {
    for (auto _ : state) f = measure_swarm(robots, kinematic, 1.0);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  if (robots > 0) swarm_series(kinematic).emplace_back(f.robots, f.wall_per_sim_s);
  state.counters["robots"] = f.robots;
  state.counters["obstacles"] = f.obstacles;
  state.counters["wall_per_sim_s"] = f.wall_per_sim_s;
  state.counters["real_time_factor"] = 1.0 / f.wall_per_sim_s;
  state.counters["peak_rss_MiB"] = f.rss_mib;
  state.counters["cells_per_s"] = f.cells_per_s;
  state.counters["us_sense"] = 1e6 * f.phases.sense;
  state.counters["us_coverage"] = 1e6 * f.phases.coverage;
  state.counters["us_supervisor"] = 1e6 * f.phases.supervisor;
  state.counters["us_control"] = 1e6 * f.phases.control;
  state.counters["us_world"] = 1e6 * f.phases.world;
  state.counters["us_measure"] = 1e6 * f.phases.measure;
}
BENCHMARK(BM_Swarm)
    ->ArgsProduct({{5, 50, 200, 1000}, {1, 0}})
    ->Args({0, 1})
    ->ArgNames({"robots", "kinematic"})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// The least-squares slope of log(wall per simulated second) on log(robots) over this run's
// BM_Swarm rows: the cost exponent (1 is linear in robots).
void BM_SwarmScaling(benchmark::State& state) {
  for (auto _ : state) {
  }
  for (const bool kinematic : {true, false}) {
    const auto& series = swarm_series(kinematic);
    if (series.size() < 2) continue;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [n, w] : series) {
      const double x = std::log(n), y = std::log(w);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
    }
    const double m = static_cast<double>(series.size());
    state.counters[kinematic ? "exponent_kinematic" : "exponent_bullet"] =
        (m * sxy - sx * sy) / (m * sxx - sx * sx);
  }
}
BENCHMARK(BM_SwarmScaling)->Iterations(1);

}  // namespace
}  // namespace covsim

BENCHMARK_MAIN();
