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
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "app/run.hpp"
#include "app/simulation.hpp"
#include "core/team.hpp"
#include "io/mesh_loader.hpp"
#include "io/scene.hpp"
#include "io/video.hpp"
#include "render/renderer.hpp"
#include "world/bullet_world.hpp"
#include "world/kinematic_world.hpp"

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

// Five robot cameras at 320 x 240 in the paper scene's first pose. encode 0: bare render
// and readback (depth 1: of the depth image too); 1: the full path of a run, render, readback,
// mosaic and H.264 encoding of video/robots.mp4 on this thread; 2: the same with MPEG-4 part 2
// (mp4v). Frames/s counts camera frames.
void BM_RobotCameras(benchmark::State& state) {
  const bool encode = state.range(0) != 0;
  const char* codec = state.range(0) == 2 ? "mp4v" : "avc1";
  const bool with_depth = state.range(1) != 0;
  const Scene scene = load_scene(paper_scene());
  RenderOptions opt;
  opt.robot_mesh = load_mesh(scene.robot_mesh);
  opt.obstacle_mesh = load_mesh(scene.render.obstacle_mesh);
  Renderer renderer(opt);
  RenderScene frame;
  frame.domain = scene.domain;
  frame.robots = scene.robots;
  frame.obstacles = scene.obstacles;
  frame.sensing = scene.sensing;
  frame.robot_colours.assign(scene.robots.size(), Eigen::Vector3f(0.2f, 0.4f, 0.8f));
  std::vector<BgrImage> cams(scene.robots.size());
  DepthImage depth;
  BgrImage robots_mosaic;
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("covsim_bench_" + std::to_string(::getpid()) + ".mp4");
  std::optional<VideoFile> video;
  std::int64_t frames = 0;
  for (auto _ : state) {
    std::vector<const BgrImage*> tiles;
    for (std::size_t i = 0; i < cams.size(); ++i) {
      frame.robots[i].theta += 0.01;  // a new picture each time
      renderer.robot_camera(frame, i, cams[i], with_depth ? &depth : nullptr);
      tiles.push_back(&cams[i]);
    }
    frames += static_cast<std::int64_t>(cams.size());
    if (!encode) continue;
    mosaic(tiles, robots_mosaic);
    if (!video) video.emplace(file, robots_mosaic.width, robots_mosaic.height, 10.0, codec);
    video->write(robots_mosaic);
  }
  if (video) {
    state.SetLabel(video->codec());
    video->close();
    std::filesystem::remove(video->path());
  }
  state.counters["camera_frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RobotCameras)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({2, 0})
    ->ArgNames({"encode", "depth"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The paper scene's overview at its 500 x 500 with the global map on the ground, one texel a
// cell, uploaded every frame as in a run. Frames/s counts overview frames.
void BM_Overview(benchmark::State& state) {
  const Scene scene = load_scene(paper_scene());
  RenderOptions opt;
  opt.robot_mesh = load_mesh(scene.robot_mesh);
  opt.obstacle_mesh = load_mesh(scene.render.obstacle_mesh);
  opt.overview_width = scene.render.overview_width;
  opt.overview_height = scene.render.overview_height;
  Renderer renderer(opt);
  RenderScene frame;
  frame.domain = scene.domain;
  frame.robots = scene.robots;
  frame.obstacles = scene.obstacles;
  frame.sensing = scene.sensing;
  frame.robot_colours.assign(scene.robots.size(), Eigen::Vector3f(0.2f, 0.4f, 0.8f));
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

// The paper scene for 30 s as `covsim run` does it, with the overview and all 5 robot
// cameras at 10 Hz into video/overview.mp4 and video/robots.mp4 (no plots, no heatmaps);
// codec 0: H.264 (the default), 1: mp4v.
void BM_PaperRunRendered(benchmark::State& state) {
  const Scene scene =
      load_scene(paper_scene(), {{"time.duration", "30"},
                                 {"render.codec", state.range(0) == 1 ? "mp4v" : "avc1"},
                                 {"outputs.plots", "false"},
                                 {"outputs.robot_heatmaps", "false"},
                                 {"outputs.heatmap_times", "[]"}});
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("covsim_bench_run_" + std::to_string(::getpid()));
  double wall = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    run_scene(scene, {out, 1, true, true, std::nullopt});
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::filesystem::remove_all(out);
  }
  state.counters["real_time_factor"] = 30.0 * static_cast<double>(state.iterations()) / wall;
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
