#include "output_claim.h"

#include <sys/stat.h>

#include <filesystem>

#include "mpi_ranks.h"
#include "mscale/core/error.h"
#include "mscale/io/hdf5_store.h"

namespace mscale::cli {

void requireExtension(const std::string& option, const std::string& path, const std::string& extension,
                      const std::string& format) {
  io::requireExtension(option, path, extension, format);  // the library's rule, shared with Python
}

namespace {
/// Whether two paths name one file, however spelt (a path that cannot be resolved: as written).
bool sameName(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  const auto ca = std::filesystem::weakly_canonical(a, ea), cb = std::filesystem::weakly_canonical(b, eb);
  return ea || eb ? a == b : ca == cb;
}
}  // namespace

OutputClaim claimOutputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                         const std::vector<std::string>& inputs) {
  for (size_t i = 0; i < outputs.size(); ++i) {
    io::checkWritable(outputs[i].second);
    io::refuseInputAsOutput(outputs[i].first, outputs[i].second, inputs);
    // Two outputs under one name (however spelt): the second would overwrite the first.
    for (size_t j = 0; j < i; ++j)
      if (sameName(outputs[i].second, outputs[j].second))
        throw UsageError(outputs[j].first + " and " + outputs[i].first + " name the same file " + outputs[i].second +
                         ": give each output its own name");
  }
  OutputClaim claim;
  for (const auto& out : outputs) claim.locks.push_back(std::make_unique<io::OutputLock>(out.second));
  return claim;
}

OutputClaim claimOutputsForRun(const std::vector<std::pair<std::string, std::string>>& outputs,
                               const std::vector<std::string>& inputs) {
  OutputClaim claim;
  onRootAgreed([&] { claim = claimOutputs(outputs, inputs); });
  return claim;
}

void refuseTheScanOfTheStore(const std::vector<std::pair<std::string, std::string>>& outputs, const std::string& store) {
  std::string scan;
  try {
    scan = io::StoreReader(store).stringAttribute("/", "input");
  } catch (const std::exception&) {
    return;  // the command's own reading of the store says what is wrong with it
  }
  if (scan.empty()) return;
  // The attribute is the path as analyze was given it: relative to a folder no longer known.
  // Taken here from the current folder and from the store's (`analyze waves.ply -o waves.h5`).
  std::vector<std::string> places{scan};
  if (std::filesystem::path(scan).is_relative())
    places.push_back((std::filesystem::path(store).parent_path() / scan).string());
  for (const std::string& place : places) {
    struct stat in;
    if (::stat(place.c_str(), &in) != 0) continue;
    for (const auto& [option, path] : outputs) {
      struct stat out;
      if (::stat(path.c_str(), &out) == 0 && out.st_dev == in.st_dev && out.st_ino == in.st_ino)
        throw UsageError(option + " " + path + " is " + (path == scan ? "" : scan + ", ") + "the scan " + store +
                         " was made from (its input attribute): writing it would destroy the analysed data; give "
                         "another output name");
    }
  }
}

std::string regionFile(const std::string& roi) {
  if (roi.rfind("ids:", 0) == 0 || roi.rfind("ply:", 0) == 0) return roi.substr(4);
  return "";
}

}  // namespace mscale::cli
