#include "support/test_support.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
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

std::string dataFile(const std::string& rel) {
  const std::string p = std::string(MSCALE_DATA_DIR) + "/" + rel;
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

}  // namespace mscale::test
