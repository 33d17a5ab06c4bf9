// The subcommands of the mscale CLI, one file each (tools/cmd_*.cpp): each declares its command
// line once (xCommandLine) and runs it (cmdX).
#pragma once
#include <vector>

#include "command_line.h"

namespace mscale::cli {

int cmdInfo(int argc, char** argv);
int cmdSynth(int argc, char** argv);
int cmdNormals(int argc, char** argv);
int cmdExport(int argc, char** argv);
int cmdAnalyze(int argc, char** argv);
int cmdScales(int argc, char** argv);
int cmdEdit(int argc, char** argv);
int cmdIgss(int argc, char** argv);
int cmdSimplify(int argc, char** argv);
int cmdCurvature(int argc, char** argv);
int cmdSalient(int argc, char** argv);
int cmdView(int argc, char** argv);

CommandLine infoCommandLine();
CommandLine synthCommandLine();
CommandLine normalsCommandLine();
CommandLine exportCommandLine();
CommandLine analyzeCommandLine();
CommandLine scalesCommandLine();
CommandLine editCommandLine();
CommandLine igssCommandLine();
CommandLine simplifyCommandLine();
CommandLine curvatureCommandLine();
CommandLine salientCommandLine();
CommandLine viewCommandLine();

/// The run summaries' words for a spacing that could not be estimated
/// (engine::ScanSummary::spacingFromBounds), after its value.
inline constexpr const char* kSpacingFromBounds = " (from the bounds: fewer than 7 distinct points to estimate it from)";

/// Every subcommand's command line, as parsed (for the tests of --help and --config).
std::vector<CommandLine> allCommandLines();

}  // namespace mscale::cli
