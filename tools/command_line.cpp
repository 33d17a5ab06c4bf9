#include "command_line.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>

#include "mscale/core/error.h"

namespace mscale::cli {

namespace {
struct Spec {
  std::string name, metavar, help, dflt;
  bool isFlag = false;
  CLI::Option* option = nullptr;
};
struct Positional {
  std::string name, help;
  bool optional = false;
  CLI::Option* option = nullptr;
};

/// The names CLI11 knows an option by: a one-letter name is a short option; -o, -n and -h are
/// the short forms of output, points and help.
std::string cli11Names(const std::string& name) {
  if (name.size() == 1) return "-" + name;
  if (name == "output") return "-o,--output";
  if (name == "points") return "-n,--points";
  if (name == "help") return "-h,--help";
  return "--" + name;
}

/// The option a token names before CLI11 sees it: the CLI has always taken -name and --name
/// alike, and -o, --o, -output and --output alike; CLI11 takes only --name and -x.
std::string canonicalName(const std::string& name) {
  if (name == "o") return "output";
  if (name == "n") return "points";
  if (name == "h") return "help";
  return name;
}

std::string dashed(const std::string& name) { return name.size() == 1 ? "-" + name : "--" + name; }

/// "-x..." is an option unless it is a number ("-1,2" as a positional or a value).
bool looksLikeOption(const std::string& a) {
  return a.size() > 1 && a[0] == '-' && !(std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.');
}
}  // namespace

struct CommandLine::Impl {
  std::string command, synopsis, description, commandLine;
  CLI::App app;
  std::deque<Spec> specs;
  std::deque<Positional> positionals;
  std::vector<std::string> positionalValues;

  Impl(std::string c, std::string s, std::string d)
      : command(std::move(c)), synopsis(std::move(s)), description(std::move(d)), app(description, "mscale " + command) {
    app.set_help_flag();  // ours, below: help is printed after the arguments are checked, as before
    app.allow_extras();   // unknown options and extra arguments: refused below with our message
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  }

  const Spec* find(const std::string& name) const {
    for (const auto& s : specs)
      if (s.name == name) return &s;
    return nullptr;
  }
  const Positional* findPositional(const std::string& name) const {
    for (const auto& p : positionals)
      if (p.name == name) return &p;
    return nullptr;
  }
  // main() prefixes "mscale COMMAND: error: ".
  [[noreturn]] void usage(const std::string& what) const { throw UsageError(what); }

  /// argv in the form CLI11 parses, reversed as App::parse wants it: each option under its
  /// CLI11 name, its value a token of its own (passed verbatim, even "-1,2" or "-x"), a flag
  /// with "=value" and a value option without its value refused with the messages of before.
  std::vector<std::string> tokens(int argc, char** argv) const {
    std::vector<std::string> out;
    for (int i = 0; i < argc; ++i) {
      const std::string a = argv[i];
      if (!looksLikeOption(a)) {
        out.push_back(a);
        continue;
      }
      std::string name = a.substr(a[1] == '-' ? 2 : 1), val;
      const size_t eq = name.find('=');
      const bool inlineVal = eq != std::string::npos;
      if (inlineVal) {
        val = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      name = canonicalName(name);
      const Spec* spec = find(name);
      if (!spec) usage("unknown option '" + a + "' (see --help)");  // "--" included: no end-of-options marker
      out.push_back(dashed(name));
      if (spec->isFlag) {
        if (inlineVal) usage("--" + name + " takes no value");
        continue;
      }
      if (!inlineVal) {
        if (i + 1 >= argc) usage("--" + name + " needs a value (" + spec->metavar + ")");
        val = argv[++i];
      }
      out.push_back(val);
    }
    std::reverse(out.begin(), out.end());
    return out;
  }
};

CommandLine::CommandLine(std::string command, std::string synopsis, std::string description)
    : impl_(new Impl(std::move(command), std::move(synopsis), std::move(description))) {
  flag("help", "show this help and exit");
}
CommandLine::~CommandLine() = default;
CommandLine::CommandLine(CommandLine&&) noexcept = default;
CommandLine& CommandLine::operator=(CommandLine&&) noexcept = default;

CommandLine& CommandLine::value(const std::string& n, const std::string& m, const std::string& h, const std::string& d) {
  Spec& s = impl_->specs.emplace_back(Spec{n, m, h, d, false, nullptr});
  s.option = impl_->app.add_option(cli11Names(n), h)->type_name(m);
  if (!d.empty()) s.option->default_str(d);
  return *this;
}

CommandLine& CommandLine::flag(const std::string& n, const std::string& h) {
  Spec& s = impl_->specs.emplace_back(Spec{n, "", h, "", true, nullptr});
  s.option = impl_->app.add_flag(cli11Names(n), h);
  return *this;
}

CommandLine& CommandLine::positional(const std::string& n, const std::string& h, bool optional) {
  Positional& p = impl_->positionals.emplace_back(Positional{n, h, optional, nullptr});
  // Not ->required(): a missing argument is refused after --help is honoured, as before.
  p.option = impl_->app.add_option(n, h)->type_name("");
  return *this;
}

CommandLine& CommandLine::engineFlags() {
  value("threads", "N", "worker threads (default: all cores)");
  value("memory", "SIZE", "memory budget, e.g. 512M or 2G", "1G");
  value("config", "FILE", "TOML configuration (flags override it)");
  value("tile-points", "N", "points per tile (default: derived from --memory)");
  flag("quiet", "no progress output");
  flag("resume", "continue an interrupted run from its journal");
  value("plan-only", "RANKS",
        "print the plan of a run over RANKS MPI ranks (load balance, halo overhead; JSON on stdout) and stop");
  return *this;
}

CommandLine& CommandLine::configFlag(const std::string& table) {
  return value("config", "FILE",
               "a TOML file with a [" + table + "] table (configs/" + table + ".toml lists every key); flags override it");
}

bool CommandLine::parse(int argc, char** argv) {
  Impl& m = *impl_;
  m.commandLine = "mscale " + m.command;
  for (int i = 0; i < argc; ++i) m.commandLine += std::string(" ") + argv[i];
  std::vector<std::string> args = m.tokens(argc, argv);
  try {
    m.app.parse(args);
  } catch (const CLI::ParseError& e) {
    m.usage(e.what());
  }
  const auto extra = m.app.remaining();
  if (!extra.empty()) m.usage("unexpected argument '" + extra.front() + "'");
  if (has("help")) {
    std::fputs(helpText().c_str(), stdout);
    return false;
  }
  for (const auto& p : m.positionals)
    if (!p.optional && p.option->count() == 0) m.usage("missing argument " + p.name + " (see --help)");
  return true;
}

bool CommandLine::given(const std::string& name) const {
  if (const Spec* s = impl_->find(name)) return s->option->count() > 0;
  if (const Positional* p = impl_->findPositional(name)) return p->option->count() > 0;
  return false;
}

bool CommandLine::has(const std::string& name) const {
  if (given(name)) return true;
  const Spec* s = impl_->find(name);
  return s && !s->isFlag && !s->dflt.empty();
}

std::string CommandLine::get(const std::string& name) const {
  const CLI::Option* option = nullptr;
  std::string dflt;
  if (const Spec* s = impl_->find(name)) {
    if (s->isFlag) return s->option->count() ? "1" : "";
    option = s->option;
    dflt = s->dflt;
  } else if (const Positional* p = impl_->findPositional(name)) {
    option = p->option;
  }
  if (!option || option->count() == 0) return dflt;
  return option->results().back();  // the last one given wins, as it always has
}

double CommandLine::getDouble(const std::string& n) const {
  const std::string v = get(n);
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(d)) throw UsageError("--" + n + ": '" + v + "' is not a number");
  return d;
}

long long CommandLine::getInt(const std::string& n) const {
  const std::string v = get(n);
  char* end = nullptr;
  const long long d = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0') throw UsageError("--" + n + ": '" + v + "' is not an integer");
  return d;
}

std::vector<double> CommandLine::getPositiveList(const std::string& name) const {
  const std::string list = get(name);
  std::vector<double> out;
  for (size_t a = 0; a <= list.size();) {
    size_t b = list.find(',', a);
    if (b == std::string::npos) b = list.size();
    const std::string item = list.substr(a, b - a);
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !(x > 0) || !std::isfinite(x))
      throw UsageError("--" + name + ": '" + item + "' is not a positive number");
    out.push_back(x);
    a = b + 1;
  }
  return out;
}

std::string CommandLine::commandLine() const { return impl_->commandLine; }
const std::string& CommandLine::command() const { return impl_->command; }

std::string CommandLine::helpText() const {
  const Impl& m = *impl_;
  auto line = [](const std::string& left, const std::string& right) {
    std::string l = "  " + left;
    if (l.size() < 26) l.resize(26, ' ');
    else l += "  ";
    return l + right + "\n";
  };
  std::string text = "usage: mscale " + m.command + " " + m.synopsis + "\n\n" + m.app.get_description() + "\n\n";
  // From CLI11's list of what it accepts, so that nothing it parses is left out of the help.
  std::string arguments, options;
  for (const CLI::Option* o : m.app.get_options()) {
    if (o->get_positional() && o->get_lnames().empty() && o->get_snames().empty()) {
      arguments += line(o->get_name(true), o->get_description());
      continue;
    }
    std::string left;
    for (const auto& s : o->get_snames()) left += (left.empty() ? "-" : ", -") + s;
    for (const auto& l : o->get_lnames()) left += (left.empty() ? "--" : ", --") + l;
    if (!o->get_type_name().empty()) left += " " + o->get_type_name();
    const std::string dflt = o->get_default_str();
    options += line(left, o->get_description() + (dflt.empty() ? "" : " (default " + dflt + ")"));
  }
  if (!arguments.empty()) text += "arguments:\n" + arguments + "\n";
  return text + "options:\n" + options;
}

std::vector<CommandLine::Accepted> CommandLine::accepted() const {
  std::vector<Accepted> out;
  for (const CLI::Option* o : impl_->app.get_options()) {
    Accepted a;
    for (const auto& s : o->get_snames()) a.names.push_back("-" + s);
    for (const auto& l : o->get_lnames()) a.names.push_back("--" + l);
    a.positional = a.names.empty();
    if (a.positional) a.names.push_back(o->get_name(true));
    a.help = o->get_description();
    a.dflt = o->get_default_str();
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace mscale::cli
