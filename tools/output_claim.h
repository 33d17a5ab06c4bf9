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
/// Refuses (UsageError, exit 2) an output that is the scan the analysis store `store` was made
/// from (its `input` attribute, as analyze was given it, e.g. `edit waves.h5 -o waves.ply`
/// beside it): it is not among the command's inputs, yet writing it destroys the analysed data.
/// A store that cannot be read, or whose input is not a file here, refuses nothing.
void refuseTheScanOfTheStore(const std::vector<std::pair<std::string, std::string>>& outputs, const std::string& store);

/// The file a region names (ids:FILE, ply:FILE), to list among the inputs; "" otherwise.
std::string regionFile(const std::string& roi);

}  // namespace mscale::cli
