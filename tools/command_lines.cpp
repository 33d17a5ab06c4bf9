#include "commands.h"

namespace mscale::cli {

std::vector<CommandLine> allCommandLines() {
  std::vector<CommandLine> all;
  for (auto make : {infoCommandLine, synthCommandLine, normalsCommandLine, analyzeCommandLine, scalesCommandLine,
                    editCommandLine, exportCommandLine, curvatureCommandLine, salientCommandLine, igssCommandLine,
                    simplifyCommandLine, viewCommandLine})
    all.push_back(make());
  return all;
}

}  // namespace mscale::cli
