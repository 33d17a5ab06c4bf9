#include "support/test_support.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace mscale::test {
namespace {
struct Cleanup {
  std::vector<std::string> dirs;
  ~Cleanup() {
    for (const auto& d : dirs) {
      std::string cmd = "rm -rf '" + d + "'";
      if (std::system(cmd.c_str()) != 0) {
      }
    }
  }
} g_cleanup;
std::vector<std::string>& created() { return g_cleanup.dirs; }
}  // namespace

std::string tempDir(const std::string& tag) {
  std::string tmpl = "/tmp/mscale-test-" + tag + "-XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  const char* d = mkdtemp(buf.data());
  if (!d) std::abort();
  created().push_back(d);
  return d;
}

std::string dataFolder() {
  // The environment overrides the configured folder: MSCALE_DATA_DIR=/nowhere ctest shows
  // which cases skip on a machine without the data.
  const char* env = std::getenv("MSCALE_DATA_DIR");
  return env && *env ? env : MSCALE_DATA_DIR;
}

std::string dataFile(const std::string& rel) {
  const std::string p = dataFolder() + "/" + rel;
  return fileExists(p) ? p : "";
}

bool fileExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

RunResult runMscale(const std::string& args) {
  const std::string dir = tempDir("run");
  const std::string cmd = std::string("'") + MSCALE_BINARY + "' " + args + " >'" + dir + "/out' 2>'" + dir + "/err' </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (WIFSIGNALED(status)) r.exitCode = 128 + WTERMSIG(status);
  r.out = readText(dir + "/out");
  r.err = readText(dir + "/err");
  return r;
}

std::array<double, 2> waveAmplitudes(const std::vector<double>& xyz, double lambda1, double lambda2, double lo,
                                     double hi) {
  double M[5][5] = {{0}}, b[5] = {0};
  for (size_t i = 0; i < xyz.size() / 3; ++i) {
    const double* q = &xyz[3 * i];
    if (q[0] < lo || q[0] > hi || q[1] < lo || q[1] > hi) continue;
    const double f[5] = {1, std::sin(2 * M_PI * q[0] / lambda1), std::cos(2 * M_PI * q[0] / lambda1),
                         std::sin(2 * M_PI * q[0] / lambda2), std::cos(2 * M_PI * q[0] / lambda2)};
    for (int u = 0; u < 5; ++u) {
      b[u] += f[u] * q[2];
      for (int v = 0; v < 5; ++v) M[u][v] += f[u] * f[v];
    }
  }
  for (int c = 0; c < 5; ++c)  // Gauss-Jordan: the system is well conditioned
    for (int r = 0; r < 5; ++r) {
      if (r == c) continue;
      const double f = M[r][c] / M[c][c];
      for (int v = 0; v < 5; ++v) M[r][v] -= f * M[c][v];
      b[r] -= f * b[c];
    }
  double x[5];
  for (int u = 0; u < 5; ++u) x[u] = b[u] / M[u][u];
  return {std::hypot(x[1], x[2]), std::hypot(x[3], x[4])};
}

namespace {
/// Forks and execs mscale with `args`; `child` runs in the child first.
template <class Child>
pid_t spawnMscale(const std::vector<std::string>& args, const std::string& errPath, Child child) {
  std::vector<char*> argv{const_cast<char*>(MSCALE_BINARY)};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!errPath.empty() && !freopen(errPath.c_str(), "w", stderr)) _exit(126);
    if (!freopen("/dev/null", "w", stdout)) _exit(126);
    child();
    execv(MSCALE_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}
}  // namespace

RunResult runMscaleWithFileLimit(const std::vector<std::string>& args, uint64_t bytes) {
  const std::string err = tempDir("run") + "/err";
  const pid_t pid = spawnMscale(args, err, [bytes] {
    // SIGXFSZ keeps its default action (a kill), as under a user's `ulimit -f`: mscale itself
    // must turn the limit into a failed write.
    const rlimit lim{rlim_t(bytes), rlim_t(bytes)};
    if (setrlimit(RLIMIT_FSIZE, &lim) != 0) _exit(125);
  });
  int status = 0;
  waitpid(pid, &status, 0);
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.err = readText(err);
  return r;
}

namespace {
/// Polls `ready` every millisecond for at most `limitMs`; once it holds, waits `delay` seconds,
/// sends `signal` to `pid` and times the exit. Returns unsent if the run ended first.
template <class Ready>
SignalledRun signalWhen(pid_t pid, Ready ready, double delay, int signal, int limitMs) {
  SignalledRun r;
  auto sentAt = std::chrono::steady_clock::now();
  for (int t = 0; t < limitMs && !r.sent; ++t) {
    if (ready()) {
      usleep(useconds_t(delay * 1e6));
      sentAt = std::chrono::steady_clock::now();
      kill(pid, signal);
      r.sent = true;
    }
    if (!r.sent && waitpid(pid, &r.status, WNOHANG) == pid) return r;
    usleep(1000);
  }
  waitpid(pid, &r.status, 0);
  r.secondsToExit = std::chrono::duration<double>(std::chrono::steady_clock::now() - sentAt).count();
  return r;
}
}  // namespace

SignalledRun signalOnceJournaled(const std::vector<std::string>& args, const std::string& journal, size_t lines,
                                 int signal, const std::string& errPath) {
  const pid_t pid = spawnMscale(args, errPath, [] {});
  auto journaled = [&] {
    std::ifstream j(journal);
    size_t n = 0;
    for (std::string l; std::getline(j, l);) ++n;
    return n >= lines;
  };
  return signalWhen(pid, journaled, 0.0, signal, 60000);  // at most a minute
}

SignalledRun signalOnceExists(const std::vector<std::string>& args, const std::string& path, double delay, int signal,
                              const std::string& errPath) {
  const pid_t pid = spawnMscale(args, errPath, [] {});
  return signalWhen(pid, [&] { return fileExists(path); }, delay, signal, 120000);  // at most two minutes
}

void expectRefused(const std::string& args, const std::string& needle) {
  const RunResult r = runMscale(args);
  EXPECT_EQ(r.exitCode, 2) << "mscale " << args << "\n" << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "mscale " << args << ": no '" << needle << "' in\n" << r.err;
}

PointSet attributedSheet(int side, double h) {
  PointSet p;
  p.attributes = {{"red", ScalarType::UInt8, {}},       {"green", ScalarType::UInt8, {}},
                  {"blue", ScalarType::UInt8, {}},      {"intensity", ScalarType::UInt16, {}},
                  {"classification", ScalarType::UInt8, {}}, {"confidence", ScalarType::Float32, {}}};
  const double L = side * h;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const int i = y * side + x;
      const double px = x * h, py = y * h;
      p.positions.insert(p.positions.end(), {px, py, 0.02 * L * std::sin(2 * M_PI * px / (0.25 * L)) +
                                                         0.004 * L * std::sin(2 * M_PI * py / (0.05 * L))});
      const double v[6] = {double(i % 256), double(i * 7 % 256), double(255 - i % 256), double(i * 131 % 65536),
                           double(i % 7), double(float(0.5 + 0.5 * std::sin(0.01 * i)))};
      for (int a = 0; a < 6; ++a) p.attributes[size_t(a)].values.push_back(v[a]);
    }
  for (int y = 0; y + 1 < side; ++y)
    for (int x = 0; x + 1 < side; ++x) {
      const uint32_t a = uint32_t(y * side + x), s = uint32_t(side);
      p.faces.push_back({a, a + 1, a + s});
      p.faces.push_back({a + 1, a + s + 1, a + s});
    }
  p.ids.resize(p.size());
  for (size_t i = 0; i < p.ids.size(); ++i) p.ids[i] = i;
  return p;
}

StderrCapture::StderrCapture() : path_(tempDir("stderr") + "/err.txt") {
  std::fflush(stderr);
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("StderrCapture: cannot create " + path_);
  saved_ = ::dup(STDERR_FILENO);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
}

StderrCapture::~StderrCapture() { finish(); }

std::string StderrCapture::finish() {
  if (saved_ < 0) return readText(path_);
  std::fflush(stderr);
  ::dup2(saved_, STDERR_FILENO);
  ::close(saved_);
  saved_ = -1;
  return readText(path_);
}

}  // namespace mscale::test
