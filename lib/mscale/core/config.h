// Config: a subcommand's TOML configuration (configs/<subcommand>.toml), read once.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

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

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mscale
