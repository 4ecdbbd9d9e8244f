// covsim-bench: throughput of the footprint pass and real-time factor of whole runs.
//   build/release/covsim-bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <string>

#include "app/simulation.hpp"
#include "core/team.hpp"
#include "io/scene.hpp"

namespace covsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string paper_scene() { return std::string(COVSIM_SOURCE_DIR) + "/scenes/panagou2015.yaml"; }

// The paper's 5 robots at grid 0.05. The time step is so small that no cell reaches C*:
// every visited cell is evaluated (the worst case; real runs skip covered groups).
struct PaperTeam {
  CoverageTeam team{make_grid(Domain{0, 0, 25, 25}, 0.05), {Obstacle{{11, 15}, 1, 1}, Obstacle{{15, 5}, 1, 1}}, 5,
                    SensingParams{6.0, kPi / 6.0}, CoverageParams{0.7, 0.3, 1.0}, LawMap::own};
  std::vector<Pose> poses{{5, 5, 0.3}, {20, 4, 2.0}, {12, 11, -1.0}, {4, 20, -0.5}, {20, 20, 3.0}};
  std::int64_t evaluated = 0, steps = 0;

  void count_and_turn() {
    for (std::size_t i = 0; i < poses.size(); ++i) {
      evaluated += team.sums(i).cells_evaluated;
      poses[i].theta = wrap_angle(poses[i].theta + 0.003 * static_cast<double>(i + 1));  // no repeats
    }
    ++steps;
  }
  void report(benchmark::State& state) const {
    state.SetItemsProcessed(evaluated);
    state.counters["cells_per_step"] = static_cast<double>(evaluated) / static_cast<double>(std::max<std::int64_t>(1, steps));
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
BENCHMARK(BM_FootprintCells)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMicrosecond)->UseRealTime();

// The paper scene with the supervisor until E <= 1 % (as `covsim run` does it), no file
// output: simulated seconds per wall second.
void BM_PaperRun(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const Scene scene = load_scene(paper_scene());
  double sim_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    Simulation sim(scene, threads);
    const auto t0 = std::chrono::steady_clock::now();
    while (sim.time() < scene.duration - 1e-9 && sim.global_error() > scene.covered_threshold) sim.step();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim_s += sim.time();
    benchmark::DoNotOptimize(sim.global_error());
  }
  state.counters["real_time_factor"] = sim_s / wall_s;
}
BENCHMARK(BM_PaperRun)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace covsim

BENCHMARK_MAIN();
