// Helpers shared by the test executables: temporary folders, real-data paths, running the CLI.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "mscale/core/point_set.h"

namespace mscale::test {

/// A fresh empty directory under /tmp, removed at exit of the test process.
std::string tempDir(const std::string& tag);
/// Path of a file under ../shared/data (or $MSCALE_DATA_DIR), or "" when it is absent.
std::string dataFile(const std::string& relative);
/// The folder dataFile looks in: $MSCALE_DATA_DIR, else the configured ../shared/data.
std::string dataFolder();
/// Runs the built mscale binary with `args` (a shell-quoted string); returns the exit code and
/// captures stdout and stderr.
struct RunResult {
  int exitCode;
  std::string out, err;
};
RunResult runMscale(const std::string& args);
/// Runs mscale with `args` and expects a refusal: exit code 2 and `needle` in stderr (a gtest
/// failure naming both otherwise).
void expectRefused(const std::string& args, const std::string& needle);
std::string readText(const std::string& path);
void writeText(const std::string& path, const std::string& text);
bool fileExists(const std::string& path);

/// Least-squares amplitudes of two plane waves z = c + sum_j (s_j sin + c_j cos)(2 pi x /
/// lambda_j) fitted to the points (N x 3) with lo <= x, y <= hi: the oracle of the
/// decomposition and editing tests.
std::array<double, 2> waveAmplitudes(const std::vector<double>& xyz, double lambda1, double lambda2, double lo,
                                     double hi);

/// mscale run in the background with `args` and sent `signal` once `journal` holds at least
/// `lines` lines (that many tiles journaled); stderr goes to `errPath` when given. `sent` is
/// false when the run finished first; `status` is its waitpid status; `secondsToExit` is the
/// time from the signal to the end of the process.
struct SignalledRun {
  bool sent = false;
  int status = 0;
  double secondsToExit = 0;
};
SignalledRun signalOnceJournaled(const std::vector<std::string>& args, const std::string& journal, size_t lines,
                                 int signal, const std::string& errPath = "");

/// mscale run with `args` under a file size limit of `bytes` (RLIMIT_FSIZE), SIGXFSZ left at
/// its default action as a shell's `ulimit -f` leaves it: mscale ignores it, so that a write
/// past the limit fails with EFBIG as on a full disk.
RunResult runMscaleWithFileLimit(const std::vector<std::string>& args, uint64_t bytes);

/// mscale run in the background with `args` and sent `signal` `delay` seconds after `path`
/// appears (a file or folder the run makes); as signalOnceJournaled otherwise.
SignalledRun signalOnceExists(const std::vector<std::string>& args, const std::string& path, double delay, int signal,
                              const std::string& errPath = "");

/// A side x side grid mesh (pitch h) on two plane waves, with the per-point attributes a scan
/// brings: red, green, blue (uchar), intensity (ushort), classification (uchar), confidence
/// (float), each a different function of the point index. No normals.
PointSet attributedSheet(int side, double h);

/// Everything written to file descriptor 2 while it lives (the C stream and raw writes alike),
/// for tests of what the library prints by itself.
class StderrCapture {
 public:
  StderrCapture();
  ~StderrCapture();
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;
  /// Restores fd 2 and returns what was written meanwhile.
  std::string finish();

 private:
  int saved_ = -1;
  std::string path_;
};

}  // namespace mscale::test

#define MSCALE_REQUIRE_DATA(var, rel)                                                  \
  const std::string var = mscale::test::dataFile(rel);                                 \
  if (var.empty()) GTEST_SKIP() << mscale::test::dataFolder() << "/" << rel << " is absent; skipping"
