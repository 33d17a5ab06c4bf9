// CommandLine: one subcommand's options, declared once (name, value name, help, default) and
// parsed by CLI11; the help text is made from the parser's own option list. Usage errors are
// UsageError (exit 2) naming the option; --help prints to stdout (DESIGN §5).
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace mscale::cli {

class CommandLine {
 public:
  CommandLine(std::string command, std::string synopsis, std::string description);
  ~CommandLine();
  CommandLine(CommandLine&&) noexcept;
  CommandLine& operator=(CommandLine&&) noexcept;

  /// An option that takes a value ("--threads N"); `dflt` empty means "not set". A one-letter
  /// name is a short option (-k); "output" and "points" also answer to -o and -n.
  CommandLine& value(const std::string& name, const std::string& metavar, const std::string& help,
                     const std::string& dflt = "");
  /// A switch ("--quiet").
  CommandLine& flag(const std::string& name, const std::string& help);
  /// A positional argument, required unless `optional`.
  CommandLine& positional(const std::string& name, const std::string& help, bool optional = false);
  /// The flags of the streamed subcommands: --threads --memory --config --tile-points --quiet --resume.
  CommandLine& engineFlags();
  /// --config FILE, for a subcommand whose parameters have a [table] (configs/<table>.toml).
  CommandLine& configFlag(const std::string& table);

  /// Parses argv (the arguments after the subcommand). False when --help was printed.
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;
  /// True when the user gave the option (not just its default).
  bool given(const std::string& name) const;
  std::string get(const std::string& name) const;
  double getDouble(const std::string& name) const;
  long long getInt(const std::string& name) const;
  /// A comma-separated list of positive numbers ("--radii 0.03,0.1"); UsageError naming the
  /// option and the bad item otherwise.
  std::vector<double> getPositiveList(const std::string& name) const;
  bool on(const std::string& name) const { return has(name); }
  std::string commandLine() const;

  const std::string& command() const;
  std::string helpText() const;
  /// What the parser accepts, as CLI11 holds it: for the help-completeness test.
  struct Accepted {
    std::vector<std::string> names;  // "-o", "--output", or a positional's name
    std::string help, dflt;
    bool positional = false;
  };
  std::vector<Accepted> accepted() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mscale::cli
