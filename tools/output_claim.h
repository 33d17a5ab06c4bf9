// What a subcommand writes, checked and claimed before any work (DESIGN §5: refusals before work).
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mscale/io/scan_writer.h"

namespace mscale::cli {

/// Refuses (UsageError, exit 2) an output name that does not end in `extension` (".ply",
/// ".h5"; any case): a subcommand that writes one format must not put it under another's name.
void requireExtension(const std::string& option, const std::string& path, const std::string& extension,
                      const std::string& format);

/// For each (option, path) of `outputs`: its folder exists and is writable and it is not a
/// folder (io::checkWritable), it is not the same file as any of `inputs`
/// (io::refuseInputAsOutput), and it is locked against a second run on the same output
/// (io::OutputLock). Keep the result alive while writing.
struct OutputClaim {
  std::vector<std::unique_ptr<io::OutputLock>> locks;
};
OutputClaim claimOutputs(const std::vector<std::pair<std::string, std::string>>& outputs,
                         const std::vector<std::string>& inputs);
/// claimOutputs for a streamed subcommand: in a distributed run rank 0 claims the outputs for
/// every rank, and every rank stops when that fails.
OutputClaim claimOutputsForRun(const std::vector<std::pair<std::string, std::string>>& outputs,
                               const std::vector<std::string>& inputs);
/// The file a region names (ids:FILE, ply:FILE), to list among the inputs; "" otherwise.
std::string regionFile(const std::string& roi);

}  // namespace mscale::cli
