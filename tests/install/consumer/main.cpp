// Built against an installed covsim: loads a scene (its default meshes come from the installed
// assets), steps it a little, then runs it briefly with its outputs.
//   covsim_consumer SCENE OUT_DIR
#include <covsim/app/run.hpp>
#include <covsim/app/simulation.hpp>
#include <covsim/io/assets.hpp>
#include <covsim/io/scene.hpp>
#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: covsim_consumer SCENE OUT_DIR\n");
    return 2;
  }
  try {
    covsim::Scene scene = covsim::load_scene(argv[1], {{"time.duration", "0.1"}});
    std::printf("robots: %zu\n", scene.robots.size());
    std::printf("robot mesh: %s\n", scene.robot_mesh.c_str());
    for (const auto& dir : covsim::asset_search_path())
      std::printf("asset folder: %s\n", dir.c_str());

    covsim::Simulation sim(scene, 1);
    for (int i = 0; i < 5; ++i) sim.step();
    std::printf("steps: %lld E: %.6f\n", static_cast<long long>(sim.steps()), sim.global_error());

    covsim::RunOptions opt;
    opt.out_dir = argv[2];
    opt.quiet = true;
    opt.render = false;
    covsim::run_scene(scene, opt);
    std::printf("run written to %s\n", argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "covsim_consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
