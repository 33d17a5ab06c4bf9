// Helpers shared by the test executables: temporary folders, real-data paths, running the CLI.
#pragma once
#include <string>

namespace mscale::test {

/// A fresh empty directory under /tmp, removed at exit of the test process.
std::string tempDir(const std::string& tag);
/// Path of a file under ../shared/data, or "" when the data folder is absent.
std::string dataFile(const std::string& relative);
/// Runs the built mscale binary with `args` (a shell-quoted string); returns the exit code and
/// captures stdout and stderr.
struct RunResult {
  int exitCode;
  std::string out, err;
};
RunResult runMscale(const std::string& args);
std::string readText(const std::string& path);
void writeText(const std::string& path, const std::string& text);
bool fileExists(const std::string& path);

}  // namespace mscale::test

#define MSCALE_REQUIRE_DATA(var, rel)                                                  \
  const std::string var = mscale::test::dataFile(rel);                                 \
  if (var.empty()) GTEST_SKIP() << "../shared/data/" << rel << " is absent; skipping"
