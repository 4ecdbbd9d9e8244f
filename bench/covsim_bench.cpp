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

// Cell evaluations per second: S, its gradient, the law's sums and the Q update (own and
// global maps) for the paper's 5 robots at grid 0.05, on 1 or 2 threads. The time step is
// so small that no cell reaches C*: every visited cell is evaluated (the worst case; covered
// groups are skipped in real runs).
void BM_FootprintCells(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const SensingParams sp{6.0, kPi / 6.0};
  const CoverageParams cp{0.7, 0.3, 1.0};
  const Grid g = make_grid(Domain{0, 0, 25, 25}, 0.05);
  CoverageTeam team(g, {Obstacle{{11, 15}, 1, 1}, Obstacle{{15, 5}, 1, 1}}, 5, sp, cp, LawMap::own);
  std::vector<Pose> poses{{5, 5, 0.3}, {20, 4, 2.0}, {12, 11, -1.0}, {4, 20, -0.5}, {20, 20, 3.0}};
  std::int64_t evaluated = 0, steps = 0;
  for (auto _ : state) {
    team.step(poses, 1e-6, threads);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      evaluated += team.sums(i).cells_evaluated;
      // Turn so that no footprint repeats exactly.
      poses[i].theta = wrap_angle(poses[i].theta + 0.003 * static_cast<double>(i + 1));
    }
    ++steps;
  }
  state.SetItemsProcessed(evaluated);
  state.counters["cells_per_step"] = static_cast<double>(evaluated) / static_cast<double>(std::max<std::int64_t>(1, steps));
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
