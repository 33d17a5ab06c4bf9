// The subcommands of the mscale CLI, one file each (tools/cmd_*.cpp).
#pragma once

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

}  // namespace mscale::cli
