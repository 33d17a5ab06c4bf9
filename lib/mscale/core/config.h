// Config: a subcommand's TOML configuration (configs/<subcommand>.toml), read once.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mscale/core/error.h"

namespace mscale {

/// Values of one TOML table, e.g. [normals]. Unknown keys are refused at load, so that a
/// misspelt parameter never goes unnoticed.
class Config {
 public:
  /// An empty configuration (every value from its default).
  Config();
  ~Config();
  Config(Config&&) noexcept;
  Config& operator=(Config&&) noexcept;
  /// Parses `path`; keeps table `table`; throws InputError naming the file and line on a
  /// syntax error, a file without table `table`, a key of it not in `known` (comma-separated)
  /// or a value of the wrong type. The same rule for every subcommand that takes --config.
  static Config load(const std::string& path, const std::string& table, const std::string& known);
  std::optional<double> number(const std::string& key) const;
  std::optional<bool> boolean(const std::string& key) const;
  std::optional<std::string> text(const std::string& key) const;
  /// An array of numbers ("radii = [0.03, 0.1]"); InputError on anything else.
  std::optional<std::vector<double>> numbers(const std::string& key) const;
  /// Runs `read`, which turns the key's value into a parameter and may refuse it with the
  /// CLI's message (UsageError: "k must be an integer between 3 and 1000"), and rethrows a
  /// refusal as InputError naming this file and the key's line: the value came from here,
  /// not from the flag the message may name.
  template <class Read>
  auto checked(const std::string& key, Read read) const -> decltype(read()) {
    try {
      return read();
    } catch (const UsageError& e) {
      refuse(key, e.what());
    }
  }
  [[noreturn]] void refuse(const std::string& key, const std::string& problem) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mscale
