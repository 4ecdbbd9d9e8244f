#include "covsim/app/sweep_emit.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <sstream>

#include "covsim/app/sweep_folder.hpp"
#include "covsim/io/output_dir.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// Quoted only when the shell would split or expand it.
std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
           std::strchr("/._-+=:,@%", c) != nullptr;
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

// Each attempt at a run appends to its log: an emitted job that is submitted again would
// otherwise empty the log of a complete run before covsim run finds it complete and skips it.
std::string log_redirect(const SweepPlan& plan, const SweepRun& run) {
  return " >> " + shell_quote(run_log(plan, run).string()) + " 2>&1";
}

}  // namespace

std::string shell_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& a : argv) line += (line.empty() ? "" : " ") + shell_quote(a);
  return line;
}

std::string parallel_job_list(const SweepPlan& plan, const fs::path& covsim_binary,
                              bool overwrite) {
  std::string text;
  for (const SweepRun& r : plan.runs) {
    text += shell_line(run_command(plan, r, covsim_binary, 1, overwrite)) + log_redirect(plan, r) +
            "\n";
  }
  return text;
}

std::string slurm_script(const SweepPlan& plan, const fs::path& covsim_binary, bool overwrite) {
  const SlurmResources& res = plan.spec.slurm;
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "#SBATCH --job-name=" << plan.spec.name << '\n'
    << "#SBATCH --array=0-" << plan.runs.size() - 1 << '\n'
    << "#SBATCH --time=" << res.time << '\n'
    << "#SBATCH --cpus-per-task=" << res.cpus_per_task << '\n'
    << "#SBATCH --mem=" << res.mem << '\n';
  if (res.partition) s << "#SBATCH --partition=" << *res.partition << '\n';
  for (const std::string& o : res.sbatch) s << "#SBATCH " << o << '\n';
  // sbatch splits its lines at blanks but reads double quotes, and expands '%' patterns: a
  // folder may have spaces and '%', not quotes or line breaks.
  const std::string folder = (plan.out / "slurm").string();
  if (folder.find_first_of("\"\\\n\r") != std::string::npos)
    throw OutputRefused("the sweep folder " + quoted(plan.out) +
                        " has a quote, backslash or line break, which an #SBATCH line cannot "
                        "carry; name another folder with --out");
  std::string log;
  for (char c : folder) log += c == '%' ? std::string("%%") : std::string(1, c);
  log += "/%A_%a.out";
  if (log.find_first_of(" \t") != std::string::npos) log = "\"" + log + "\"";
  s << "#SBATCH --output=" << log << '\n'
    << "# Written by covsim sweep from " << fs::absolute(plan.spec.file).string() << ": "
    << runs_word(plan.runs.size()) << ", one array task each.\n"
    << "# At the time limit Slurm sends SIGTERM: the run stops after its current step and\n"
    << "# writes its folder marked interrupted (exit 143). Submitting again skips the runs that\n"
    << "# are complete.\n";
  if (res.setup.empty()) {
    s << "set -eu\n";
  } else {
    // Unset variables are an error only after the set-up: module and virtualenv scripts
    // read some, and a failing set-up line still stops the task.
    s << "set -e\n"
      << "# slurm.setup of the sweep file:\n";
    for (const std::string& line : res.setup) s << line << '\n';
    s << "set -u\n";
  }
  s << "case \"${SLURM_ARRAY_TASK_ID:?not a Slurm array task}\" in\n";
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const SweepRun& r = plan.runs[i];
    s << "  " << i << ") exec "
      << shell_line(run_command(plan, r, covsim_binary, res.cpus_per_task, overwrite))
      << log_redirect(plan, r) << " ;;\n";
  }
  s << "  *) echo \"no run for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\n"
    << "esac\n";
  return s.str();
}

}  // namespace covsim
