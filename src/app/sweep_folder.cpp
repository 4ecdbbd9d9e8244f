#include "covsim/app/sweep_folder.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include "covsim/io/output_dir.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

constexpr const char* kSweepMarker = ".covsim-sweep";

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

}  // namespace

void check_sweep_folder(const SweepPlan& plan) {
  const fs::path& out = plan.out;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (st.type() != fs::file_type::not_found) {
    if (st.type() != fs::file_type::directory)
      throw OutputRefused(quoted(out) + " is not a folder");
    const fs::path marker = out / kSweepMarker;
    if (fs::is_regular_file(fs::symlink_status(marker, ec))) {
      std::ifstream in(marker);
      std::string first, name;
      std::getline(in, first);
      std::getline(in, name);
      if (name != "name: " + plan.spec.name)
        throw OutputRefused(quoted(out) + " holds another sweep (" + name +
                            "); name another folder with --out");
    } else if (!fs::is_empty(out, ec)) {
      throw OutputRefused(quoted(out) +
                          " is a folder that is not a covsim sweep (it has no .covsim-sweep "
                          "marker): name a new or empty folder with --out");
    }
  }
}

void prepare_sweep_folder(const SweepPlan& plan) {
  check_sweep_folder(plan);
  const fs::path& out = plan.out;
  std::error_code ec;
  fs::create_directories(out / "logs", ec);
  if (!ec) fs::create_directories(out / "slurm", ec);
  if (ec)
    throw std::runtime_error("cannot create the sweep folder " + quoted(out) + ": " + ec.message());
  write_file_atomic(out / kSweepMarker, "covsim sweep\nname: " + plan.spec.name + "\n");
  std::ifstream in(plan.spec.file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  write_file_atomic(out / "sweep.yaml", text.str());
  std::string csv = "run,folder,scene_hash";
  for (const SweepAxis& a : plan.spec.axes) csv += "," + a.key;
  csv += "\n";
  for (const SweepRun& r : plan.runs) {
    csv += r.name + "," + r.folder.string() + "," + r.scene_hash;
    for (std::size_t a = 0; a < plan.spec.axes.size(); ++a)
      csv += "," + r.overrides[plan.spec.set.size() + a].value;
    csv += "\n";
  }
  write_file_atomic(out / "runs.csv", csv);
}

bool run_is_complete(const SweepRun& r) {
  const std::optional<RunMarker> m = read_run_marker(r.folder);
  return m && m->status == RunStatus::complete && m->scene_hash == r.scene_hash;
}

fs::path run_log(const SweepPlan& plan, const SweepRun& run) {
  return plan.out / "logs" / (run.name + ".log");
}

}  // namespace covsim
