#include "covsim/app/cli.hpp"

#include <ostream>

#include "covsim/app/clean.hpp"
#include "covsim/app/command_options.hpp"
#include "covsim/app/replay.hpp"
#include "covsim/app/report.hpp"
#include "covsim/app/run_command.hpp"
#include "covsim/app/sweep.hpp"
#include "covsim/io/scene_keys.hpp"
#include "covsim/io/summary_fields.hpp"

namespace covsim {

namespace {

constexpr const char* kDescription =
    "A headless testbed for multi-robot dynamic coverage with conic (camera-like) sensing.\n"
    "Each command tells more with: covsim COMMAND --help\n";

constexpr const char* kFooter =
    "exit status: 0 done, 1 failed, 2 bad input, 130 / 143 interrupted by SIGINT / SIGTERM";

// A command without options that prints a text.
Subcommand printing(CLI::App& covsim, const char* name, const char* summary,
                    std::string (*text)()) {
  CLI::App* app = covsim.add_subcommand(name, summary);
  app->footer("exit status: 0 done, 2 bad input");
  return {app, [text](std::ostream& out, std::ostream&) {
            out << text();
            return 0;
          }};
}

std::vector<Subcommand> add_commands(CLI::App& covsim, const std::vector<std::string>& args) {
  covsim.footer(kFooter);
  covsim.formatter(help_formatter());
  // Taken over by every command made after: one heading for the options, the last of a value
  // given twice wins (as it always did in covsim), and a flag takes no value.
  covsim.option_defaults()
      ->group("options")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)
      ->disable_flag_override();
  covsim.set_help_flag("-h,--help", "this text");
  covsim.set_version_flag(
      "--version", std::string("covsim ") + COVSIM_VERSION + " (" + COVSIM_GIT_DESCRIBE + ")",
      "the version and the git describe of its source");
  covsim.require_subcommand(1);
  std::vector<Subcommand> commands = {
      add_run_command(covsim, args),
      add_sweep_command(covsim),
      add_report_command(covsim),
      add_replay_command(covsim),
      add_clean_command(covsim),
      printing(covsim, "defaults", "print a scene file with every key at its default",
               default_scene_yaml),
      printing(covsim, "reference", "print the scene key reference (Markdown)",
               scene_reference_markdown),
      printing(covsim, "summary-reference",
               "print the reference of summary.json's fields that reports read (Markdown)",
               summary_reference_markdown)};
  for (const Subcommand& c : commands) {
    c.app->group("commands");
    // A command copies the help flag before the option defaults: made again, it is under
    // "options" with the rest, and last.
    c.app->set_help_flag("-h,--help", "this text");
  }
  return commands;
}

}  // namespace

int cli_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App covsim(kDescription, "covsim");
  const std::vector<Subcommand> commands = add_commands(covsim, args);
  if (args.empty()) {
    err << covsim.help();
    return 2;
  }
  try {
    covsim.parse(std::vector<std::string>(args.rbegin(), args.rend()));
  } catch (const CLI::CallForVersion& v) {
    out << v.what() << '\n';
    return 0;
  } catch (const CLI::Success&) {
    const CLI::App* chosen = chosen_command(covsim);
    out << (chosen != nullptr ? chosen->help() : covsim.help());
    return 0;
  } catch (const CLI::ParseError& e) {
    const UsageProblem p = usage_problem(covsim, e);
    return exit_status(p.command, std::make_exception_ptr(UsageError(p.message)), err);
  }
  for (const Subcommand& c : commands) {
    if (!c.app->parsed()) continue;
    try {
      return c.run(out, err);
    } catch (...) {
      return exit_status(c.app->get_name(), std::current_exception(), err);
    }
  }
  return exit_status("", std::make_exception_ptr(UsageError("no command given")), err);
}

}  // namespace covsim
