// Options: a small declarative command-line parser for the subcommands. Each subcommand
// declares its options once (name, value name, help, default); parse() refuses unknown
// options and missing values with a UsageError (exit 2), and --help prints the usage.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mscale/io/scan_writer.h"

namespace mscale::cli {

/// For the subcommands whose column solids allocate and free ~100 MB buffers per radius and
/// axis (curvature, salient): keeps glibc from unmapping and mapping each one again (page
/// faults were 15% of the time on igea at r = 0.03).
void keepLargeAllocations();

/// Refuses (UsageError, exit 2) an output name that does not end in `extension` (".ply",
/// ".h5"; any case): a subcommand that writes one format must not put it under another's name.
void requireExtension(const std::string& option, const std::string& path, const std::string& extension,
                      const std::string& format);

/// What a subcommand writes, claimed before any work (DESIGN §5): for each (option, path) of
/// `outputs`, its folder exists and is writable and it is not a folder (io::checkWritable), it
/// is not the same file as any of `inputs` (io::refuseInputAsOutput), and it is locked against
/// a second run on the same output (io::OutputLock). Keep the result alive while writing.
struct OutputClaim {
  std::vector<std::unique_ptr<io::OutputLock>> locks;
};
OutputClaim claimOutputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                         const std::vector<std::string>& inputs);
/// The file a region names (ids:FILE, ply:FILE), to list among the inputs; "" otherwise.
std::string regionFile(const std::string& roi);

class Options {
 public:
  Options(std::string command, std::string synopsis, std::string description);
  /// A flag that takes a value ("--threads N"); `dflt` empty means "not set".
  Options& value(const std::string& name, const std::string& metavar, const std::string& help,
                 const std::string& dflt = "");
  /// A boolean switch ("--quiet").
  Options& flag(const std::string& name, const std::string& help);
  /// A positional argument, required unless `optional`.
  Options& positional(const std::string& name, const std::string& help, bool optional = false);
  /// The flags every streamed subcommand takes: --threads --memory --config --quiet --resume.
  Options& engineFlags();

  /// Parses argv (after the subcommand). Returns false if --help was printed.
  bool parse(int argc, char** argv);

  bool has(const std::string& name) const;
  /// True when the user gave the option (not just its default).
  bool given(const std::string& name) const { return given_.count(name) > 0; }
  std::string get(const std::string& name) const;
  double getDouble(const std::string& name) const;
  long long getInt(const std::string& name) const;
  /// A comma-separated list of positive numbers ("--radii 0.03,0.1"); UsageError naming the
  /// option and the bad item otherwise.
  std::vector<double> getPositiveList(const std::string& name) const;
  bool on(const std::string& name) const { return has(name); }
  std::string commandLine() const { return commandLine_; }
  void printHelp() const;

 private:
  struct Spec {
    std::string name, metavar, help, dflt;
    bool isFlag;
  };
  std::string command_, synopsis_, description_, commandLine_;
  std::vector<Spec> specs_;
  std::vector<std::pair<std::string, std::string>> positionals_;
  std::vector<bool> positionalOptional_;
  std::map<std::string, std::string> values_;
  std::map<std::string, bool> given_;
};

}  // namespace mscale::cli
