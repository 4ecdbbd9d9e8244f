#include "covsim/app/command_line.hpp"

#include <algorithm>
#include <charconv>
#include <ostream>
#include <sstream>

#include "covsim/app/command_options.hpp"
#include "covsim/io/output_dir.hpp"
#include "covsim/io/scene.hpp"

namespace covsim {

int exit_status(const std::string& command, const std::exception_ptr& e, std::ostream& err) {
  const std::string who = command.empty() ? "covsim" : "covsim " + command;
  try {
    std::rethrow_exception(e);
  } catch (const UsageError& u) {
    err << who << ": " << u.what() << '\n' << who << ": see '" << who << " --help'\n";
    return 2;
  } catch (const SceneError& s) {
    err << who << ": " << s.what() << '\n';
    return 2;
  } catch (const BadInput& b) {
    err << who << ": " << b.what() << '\n';
    return 2;
  } catch (const OutputRefused& o) {
    err << who << ": refusing the output folder: " << o.what() << '\n';
    return 2;
  } catch (const std::exception& x) {
    err << who << ": error: " << x.what() << '\n';
    return 1;
  } catch (...) {
    err << who << ": error: an exception that is not a std::exception\n";
    return 1;
  }
}

namespace {

std::string without_dashes(const std::string& s) {
  return s.substr(std::min(s.find_first_not_of('-'), s.size()));
}

// Edits (insert, delete, replace, swap two neighbours) from a to b: the optimal string
// alignment distance, which counts a swap as one typo rather than two.
std::size_t typo_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[a.size()][b.size()];
}

}  // namespace

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string w = without_dashes(word);
  if (w.empty()) return {};
  std::string best;
  // Two typos at most, and fewer than half the name's letters: "fly" is not a typo of "run".
  std::size_t best_distance = 3;
  for (const std::string& c : candidates) {
    const std::string name = without_dashes(c);
    if (w.size() >= 2 && name.size() > w.size() && name.compare(0, w.size(), w) == 0) return c;
    const std::size_t d = typo_distance(w, name);
    if (d < best_distance && 2 * d < name.size()) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

namespace {

class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter() {
    column_width(25);
    label("Positionals", "arguments");
  }

  // The usage line first, as covsim's hand-written help texts began.
  std::string make_help(const CLI::App* app, std::string name,
                        CLI::AppFormatMode mode) const override {
    std::ostringstream out;
    out << make_usage(app, name) << '\n'
        << make_description(app) << make_positionals(app) << make_groups(app, mode)
        << make_subcommands(app, mode) << '\n'
        << make_footer(app);
    return out.str();
  }

  // `usage: covsim run SCENE [options]`, named from the root down (CLI11 names the
  // subcommand alone).
  std::string make_usage(const CLI::App* app, std::string) const override {
    std::string name = app->get_name();
    for (const CLI::App* p = app->get_parent(); p != nullptr; p = p->get_parent())
      name = p->get_name() + " " + name;
    std::string words;
    for (const CLI::Option* o :
         app->get_options([](const CLI::Option* o) { return o->get_positional(); }))
      words += " " + make_option_usage(o);
    if (!app->get_subcommands({}).empty()) words += " COMMAND";
    return "usage: " + name + words + " [options]\n";
  }

  // A command's summary is already in covsim --help: its own help goes on from there.
  std::string make_description(const CLI::App* app) const override {
    std::string d = app->get_description();
    if (app->get_parent() != nullptr && d.find("\n\n") != std::string::npos)
      d = d.substr(d.find("\n\n") + 2);
    while (!d.empty() && d.back() == '\n') d.pop_back();
    return d.empty() ? d : d + "\n";
  }

  // covsim --help lists a command by its summary alone.
  std::string make_subcommand(const CLI::App* sub) const override {
    std::ostringstream out;
    const std::string d = sub->get_description();
    CLI::detail::format_help(out, sub->get_name(), d.substr(0, d.find("\n\n")), column_width_);
    return out.str();
  }

  // `-h, --help`, as man pages and covsim's texts write it.
  std::string make_option_name(const CLI::Option* opt, bool positional) const override {
    if (positional) return opt->get_name(true, false);
    std::string name = opt->get_name(false, true);
    for (std::size_t i = name.find(','); i != std::string::npos; i = name.find(',', i + 2))
      name.replace(i, 1, ", ");
    return name;
  }

  // The value's name (`DIR`, `N`) only: defaults and the environment are in the text.
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (opt->get_positional() || opt->get_type_size() == 0) return {};
    return " " + opt->get_type_name();
  }

  std::string make_option_desc(const CLI::Option* opt) const override {
    const std::string env = opt->get_envname();
    return opt->get_description() + (env.empty() ? "" : "\n(also from " + env + ")");
  }

  // A usage line's arguments: `SCENE`, `DIR...`, `[DIR...]` when it may be left out.
  std::string make_option_usage(const CLI::Option* opt) const override {
    const std::string name = opt->get_name(true, false);
    const bool many = opt->get_expected_max() > 1;
    return opt->get_required() ? name + (many ? "..." : "") : "[" + name + (many ? "...]" : "]");
  }
};

// An option's name from a CLI11 message that starts with it: `--threads: ...`.
std::string leading_name(const std::string& what) {
  const std::size_t end = what.find_first_of(": ");
  return what.substr(0, end);
}

std::vector<std::string> long_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
  }
  return names;
}

std::string with_suggestion(const std::string& what, const std::string& word,
                            const std::vector<std::string>& candidates) {
  const std::string s = did_you_mean(word, candidates);
  return s.empty() ? what : what + ": did you mean '" + s + "'?";
}

std::string unknown_option(const CLI::App& app, const std::string& arg) {
  const std::string name = arg.substr(0, arg.find('='));
  return with_suggestion("unknown option '" + name + "'", name, long_names(app));
}

// What CLI11 left over: an unknown option first (a value after it is that option's), else
// an argument too many.
std::string leftover(const CLI::App& app, const std::vector<std::string>& rest) {
  for (const std::string& a : rest) {
    if (a.size() > 1 && a[0] == '-') return unknown_option(app, a);
  }
  const std::string extra = rest.empty() ? std::string() : rest.front();
  for (const CLI::Option* p :
       app.get_options([](const CLI::Option* o) { return o->get_positional(); })) {
    if (!p->results().empty())
      return "more than one " + p->get_name() + " given ('" + p->results().front() + "' and '" +
             extra + "')";
  }
  return "'covsim " + app.get_name() + "' takes no arguments (got '" + extra + "')";
}

std::string mismatch(const CLI::App& app, const CLI::ParseError& e) {
  const std::string what = e.what();
  const std::string name = leading_name(what);
  // A flag's message names it without its dashes.
  const CLI::Option* o = app.get_option_no_throw(name);
  if (o == nullptr) o = app.get_option_no_throw("--" + name);
  if (o == nullptr) return what;
  const std::string option = "option " + o->get_name(false, true);
  if (what.find("flag override") != std::string::npos) return option + " takes no value";
  if (what.find("At Most") != std::string::npos) return option + " is given more than once";
  if (o->get_expected_min() > 1)
    return option + " needs " + std::to_string(o->get_expected_min()) + " values (" +
           o->get_name(false, true) + " " + o->get_type_name() + ")";
  return option + " needs a value";
}

std::string command_problem(const CLI::App& app, const CLI::ParseError& e) {
  const std::string what = e.what();
  // An unknown word is the likelier cause of an argument missing too (`report --bogus`).
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr ||
      (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr && !app.remaining().empty()))
    return leftover(app, app.remaining());
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr) return mismatch(app, e);
  // The value checks (integer_in, folder_name) run before any conversion could fail.
  if (dynamic_cast<const CLI::ValidationError*>(&e) != nullptr) return "option " + what;
  if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
    for (const CLI::Option* p :
         app.get_options([](const CLI::Option* o) { return o->get_positional(); })) {
      if (p->get_required() && p->count() == 0) return "no " + p->get_name() + " given";
    }
  }
  return what;
}

}  // namespace

CLI::Validator integer_in(int min, int max) {
  return CLI::Validator(
      [min, max](std::string& v) -> std::string {
        int x = 0;
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        if (ec == std::errc() && end == v.data() + v.size() && x >= min && x <= max) return {};
        return "'" + v + "' is not an integer in [" + std::to_string(min) + ", " +
               std::to_string(max) + "]";
      },
      "");
}

CLI::Validator folder_name() {
  return CLI::Validator(
      [](std::string& v) -> std::string { return v.empty() ? "the folder name is empty" : ""; },
      "");
}

std::shared_ptr<CLI::Formatter> help_formatter() { return std::make_shared<HelpFormatter>(); }

const CLI::App* chosen_command(const CLI::App& covsim) {
  const std::vector<CLI::App*> chosen = covsim.get_subcommands();
  return chosen.empty() ? nullptr : chosen.front();
}

UsageProblem usage_problem(const CLI::App& covsim, const CLI::ParseError& e) {
  const CLI::App* command = chosen_command(covsim);
  // Words before the command, or no command: the root's own leftovers.
  const std::vector<std::string> rest = covsim.remaining();
  if (command == nullptr || !rest.empty()) {
    if (rest.empty()) return {"", "no command given"};
    const std::string& word = rest.front();
    if (word.size() > 1 && word[0] == '-') return {"", unknown_option(covsim, word)};
    std::vector<std::string> names;
    for (const CLI::App* c : covsim.get_subcommands({})) names.push_back(c->get_name());
    return {"", with_suggestion("unknown command '" + word + "'", word, names)};
  }
  const CLI::App& app = *command;
  return {app.get_name(), command_problem(app, e)};
}

}  // namespace covsim
