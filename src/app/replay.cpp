#include "covsim/app/replay.hpp"

#include <memory>
#include <ostream>

#include "covsim/app/command_options.hpp"
#include "covsim/app/render_options.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/replay_page.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

struct ReplayArgs {
  std::string run;
  std::string out;
  bool overwrite = false;
};

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// covsim's robot colours, as in the videos and heatmaps.
std::vector<Eigen::Vector3f> robot_palette() {
  std::vector<Eigen::Vector3f> colours;
  for (std::size_t i = 0; i < 10; ++i) colours.push_back(robot_colour(i));
  return colours;
}

int replay(const ReplayArgs& a, std::ostream& out) {
  const fs::path run = a.run;
  if (!is_run_folder(run)) {
    throw BadInput(quoted(run) + ": not a run folder (no " + std::string(kRunMarker) + ")");
  }
  const fs::path file = a.out.empty() ? run / "replay.html" : fs::path(a.out);
  const fs::file_status st = fs::symlink_status(file);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw BadInput(quoted(file) + ": exists and is not a file");
  }
  if (fs::exists(st) && !a.overwrite) {
    throw BadInput(quoted(file) + ": exists (--overwrite replaces it)");
  }
  std::string page;
  try {
    page = replay_page(run, robot_palette());
  } catch (const ReplayInputError& e) {
    throw BadInput(e.what());
  }
  // A run folder's marker lists each file's size: a page of another size (or a new file) there
  // would make covsim take the folder for not its own, and never replace or clean it.
  const fs::path parent = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (check_folder(parent).state == FolderCheck::State::owned &&
      (!fs::exists(st) || fs::file_size(file) != page.size())) {
    throw BadInput(quoted(file) + ": would change the run folder " + quoted(parent) +
                   " that covsim keeps a list of; name a file outside it with --out");
  }
  write_file_atomic(file, page);
  out << "covsim: replay in " << file.string() << " (" << page.size() << " bytes)\n";
  return 0;
}

}  // namespace

void write_replay_page(const fs::path& run, const fs::path& file) {
  write_file_atomic(file, replay_page(run, robot_palette()));
}

Subcommand add_replay_command(CLI::App& covsim) {
  CLI::App* app = covsim.add_subcommand(
      "replay", "write a run folder's replay page: one HTML file that plays the run back");
  app->footer("exit status: 0 done, 1 failed, 2 bad input");
  const auto a = std::make_shared<ReplayArgs>();
  app->add_option("RUN", a->run, "the run folder")->required();
  app->add_option("--out", a->out, "the page (default RUN/replay.html)")->type_name("FILE");
  app->add_flag("--overwrite", a->overwrite, "replace an existing page");
  return {app, [a](std::ostream& out, std::ostream&) { return replay(*a, out); }};
}

}  // namespace covsim
