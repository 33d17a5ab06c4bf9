#include "mscale/engine/work_dir.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "mscale/core/error.h"

namespace mscale::engine {

std::string fileIdentity(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return "missing";
  return std::to_string(st.st_size) + ":" + std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
}

static std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// What a manifest (lines "key value") changed first, for --resume's refusal: "its signature
/// was A, now B" (the stage's options), or its input, its identity (the input changed), ...
static std::string firstDifference(const std::string& earlier, const std::string& now) {
  std::istringstream a(earlier), b(now);
  for (std::string x, y; std::getline(b, y);) {
    if (!std::getline(a, x)) return "its record of the run is cut short";
    if (x == y) continue;
    const size_t k = y.find(' ');
    const std::string key = y.substr(0, k);
    auto value = [&](const std::string& line) { return line.compare(0, k + 1, key + " ") == 0 ? line.substr(k + 1) : line; };
    return "its " + key + " was '" + value(x) + "', now '" + value(y) + "'";
  }
  return "its record of the run has more lines";
}

std::set<uint64_t> WorkDir::open(const std::string& manifest, bool resume, const RunContext& context) {
  namespace fs = std::filesystem;
  std::set<uint64_t> done;
  std::error_code ec;
  const bool exists = fs::exists(file("manifest"), ec);
  if (resume && exists) {
    const std::string earlier = slurp(file("manifest"));
    if (earlier != manifest)
      throw UsageError("--resume: " + path_ + " belongs to a different run (" + firstDifference(earlier, manifest) +
                       "); rerun without --resume to start afresh");
    for (const auto& entry : fs::directory_iterator(path_, ec)) {
      const std::string name = entry.path().filename().string();
      if (name != "journal" && name.rfind("journal.", 0) != 0) continue;
      std::ifstream j(entry.path());
      std::string word;
      uint64_t t;
      while (j >> word >> t)
        if (word == "tile") done.insert(t);
    }
    context.log("resuming: " + std::to_string(done.size()) + " tiles already finished");
  } else {
    if (resume) context.log("--resume: no earlier run in " + path_ + "; starting afresh");
    fs::remove_all(path_, ec);
    if (!fs::create_directories(path_, ec) && ec)
      throw IoError(path_, "cannot create the work folder: " + ec.message());
    std::ofstream m(file("manifest"));
    m << manifest;
    m.close();  // the close writes the buffer: a full disk shows only here
    if (!m) throw IoError(file("manifest"), "cannot write");
  }
  journalFd_ = ::open(file("journal").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (journalFd_ < 0) throw IoError(file("journal"), std::string("cannot open: ") + std::strerror(errno));
  return done;
}

void WorkDir::join(int rank) {
  const std::string name = file("journal." + std::to_string(rank));
  journalFd_ = ::open(name.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (journalFd_ < 0) throw IoError(name, std::string("cannot open: ") + std::strerror(errno));
}

void WorkDir::closeJournal() {
  if (journalFd_ >= 0) ::close(journalFd_);
  journalFd_ = -1;
}

void WorkDir::markDone(uint64_t tile) {
  const std::string line = "tile " + std::to_string(tile) + "\n";
  if (::write(journalFd_, line.data(), line.size()) != ssize_t(line.size()))
    throw IoError(file("journal"), std::string("write failed: ") + std::strerror(errno));
}

void WorkDir::remove() {
  closeJournal();
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace mscale::engine
