#include "fuzz_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace mscale::fuzz {

const std::string& scratchDir() {
  static const std::string dir = [] {
    const char* base = std::getenv("MSCALE_FUZZ_DIR");
    std::string d = std::string(base ? base : "/dev/shm") + "/mscale-fuzz-" + std::to_string(getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::string writeInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratchDir() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();  // the harness itself failed: not a finding
  }
  return path;
}

}  // namespace mscale::fuzz
