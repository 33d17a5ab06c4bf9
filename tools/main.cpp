// mscale: the command-line entry point. Dispatches to a subcommand and maps typed errors to
// exit codes: 0 success, 1 failure while running, 2 bad usage or bad input (DESIGN §5).
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "cli_context.h"
#include "large_allocations.h"
#include "commands.h"
#include "mpi_ranks.h"
#include "mscale/core/error.h"
#include "mscale/core/signal_cleanup.h"

namespace {

/// How a subcommand meets SIGINT and SIGTERM.
enum class Signals {
  Default,    // never polls the interrupter: the default action ends it at once, after the
              // handler of removeTempPathsOnSignals removed its OUT.part and OUT.lock
  Checked,    // polls the program's interrupter in its long loops: it stops with 128 + signal
  Resumable,  // Checked, and its journal (OUT.work) lets --resume continue
};

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
  Signals signals = Signals::Default;
  bool distributes = false;  // runs its tiles over the ranks of `mpirun -np N` (issue 17)
};

const Command kCommands[] = {
    {"info", mscale::cli::cmdInfo, "format, counts, bounds, attributes, spacing estimate"},
    {"synth", mscale::cli::cmdSynth, "deterministic synthetic scans with known ground truth", Signals::Checked},
    {"normals", mscale::cli::cmdNormals, "normal estimation and orientation through the streaming engine", Signals::Resumable, true},
    {"analyze", mscale::cli::cmdAnalyze, "GLS multi-scale analysis and decomposition (seed 002 §3-§4.2)", Signals::Resumable,
     true},
    {"scales", mscale::cli::cmdScales, "pertinent scales of a region of an analyze output (seed 002 §4.3)"},
    {"edit", mscale::cli::cmdEdit, "equalizer editing of surface features, global or local (seed 002 §5)"},
    {"igss", mscale::cli::cmdIgss, "intrinsic geometric scale space of a mesh by Ricci flow: keypoints, saliency (seed 000)",
     Signals::Checked},
    {"simplify", mscale::cli::cmdSimplify, "saliency-guided QSlim simplification of a mesh (seed 000 §4.1)"},
    {"curvature", mscale::cli::cmdCurvature, "integral-invariant principal curvatures of a mesh or an oriented cloud at several radii (seed 001)"},
    {"salient", mscale::cli::cmdSalient, "multi-scale salient features, classification, viewpoints (seed 001)"},
    {"export", mscale::cli::cmdExport, "per-point fields of an mscale HDF5 file as PLY properties"},
    {"view", mscale::cli::cmdView, "the equalizer in a browser: a local web page to edit an analyze output (seed 002 §5)", Signals::Checked},
};

void usage(FILE* out) {
  std::fprintf(out, "usage: mscale COMMAND [options]   (mscale COMMAND --help for details)\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out, "\nexit codes: 0 success, 1 failure while running, 2 bad usage or bad input, 130 and 143 stopped\n"
                   "by SIGINT and SIGTERM (normals and analyze keep their finished tiles: --resume continues)\n");
}

void onSignal(int signal) { mscale::cli::programInterrupter().request(signal); }

/// Whether this process prints error `e` of a run. In a distributed run rank 0 speaks for the
/// run: a failure in an agreed step reaches it as StoppedByPeer with the failed rank's message.
/// Another rank prints only what failed on it outside the engine's agreed steps, except usage
/// errors, the input's errors (every rank reads the same header) and interrupts, which reach
/// every rank alike and which rank 0 prints.
bool printsError(const std::exception& e) {
  if (const auto* stopped = dynamic_cast<const mscale::StoppedByPeer*>(&e)) return !stopped->silent();
  if (mscale::cli::speaksForRun()) return true;
  return !dynamic_cast<const mscale::UsageError*>(&e) && !dynamic_cast<const mscale::InputError*>(&e) &&
         !dynamic_cast<const mscale::Interrupted*>(&e);
}

/// "rank 2: " before the errors of a rank other than 0, so that the message says where it happened.
std::string rankPrefix() {
  const auto ranks = mscale::cli::programRanks();
  return ranks && !ranks->root() ? "rank " + std::to_string(ranks->rank()) + ": " : "";
}

/// Runs subcommand `c` and maps its typed errors to exit codes, printing each error once.
int runCommand(const Command& c, int argc, char** argv) {
  try {
    return c.run(argc - 2, argv + 2);
  } catch (const mscale::StoppedByPeer& e) {  // a distributed run: rank 0 says what failed where
    if (!e.silent())
      std::fprintf(stderr, "mscale %s: error: %s%s\n", c.name, e.what(),
                   c.signals == Signals::Resumable && e.exitCode() > 128
                       ? "; the finished tiles are kept: run the same command with --resume to continue"
                       : "");
    return e.exitCode();
  } catch (const mscale::Interrupted& e) {
    if (!printsError(e)) return e.exitCode();
    std::fprintf(stderr, "mscale %s: %s%s\n", c.name, e.what(),
                 c.signals == Signals::Resumable
                     ? "; the finished tiles are kept: run the same command with --resume to continue"
                     : "; run the command again to start afresh");
    return e.exitCode();
  } catch (const mscale::Error& e) {
    if (printsError(e)) std::fprintf(stderr, "mscale %s: %serror: %s\n", c.name, rankPrefix().c_str(), e.what());
    return e.exitCode();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "mscale %s: %serror: out of memory (try a smaller --memory or --tile-points)\n", c.name,
                 rankPrefix().c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mscale %s: %serror: %s\n", c.name, rankPrefix().c_str(), e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    usage(stdout);
    return 0;
  }
  if (cmd == "--version") {
    std::printf("mscale %s\n", MSCALE_VERSION);
    return 0;
  }
  mscale::cli::reexecWithHugePageMalloc(argv);
  // A file-size limit (ulimit -f) would kill the process with SIGXFSZ, leaving a .part and a
  // lock behind; ignored, the write fails with EFBIG, which the writers report (exit 1, naming
  // the output: "File too large") and clean up after.
  std::signal(SIGXFSZ, SIG_IGN);
  // Under mpirun (or srun) this process is one rank of a job: it joins it here and leaves it
  // when main returns, after every rank has agreed how the run ended.
  std::shared_ptr<void> mpi;
  try {
    if (mscale::cli::launchedByMpi()) mpi = mscale::cli::startRanks();
  } catch (const mscale::Error& e) {
    std::fprintf(stderr, "mscale: error: %s\n", e.what());
    return e.exitCode();
  }
  for (const auto& c : kCommands) {
    if (cmd != c.name) continue;
    if (const auto ranks = mscale::cli::programRanks(); ranks && ranks->size() > 1 && !c.distributes) {
      if (ranks->root())
        std::fprintf(stderr,
                     "mscale %s: error: this subcommand does not run over MPI ranks (normals and analyze do; "
                     "see the README); run it without mpirun\n",
                     c.name);
      return 2;
    }
    // A subcommand's --help is printed once, by rank 0 (the others print nothing and exit 0).
    if (const auto ranks = mscale::cli::programRanks(); ranks && !ranks->root())
      for (int a = 2; a < argc; ++a)
        if (std::string(argv[a]) == "--help" || std::string(argv[a]) == "-h") std::freopen("/dev/null", "w", stdout);
    // Only the subcommands whose long loops poll the interrupter take the signals over; the
    // others keep the default action, so a signal still ends them at once instead of being
    // noted and ignored until they finish.
    if (c.signals != Signals::Default) {
      for (int sig : {SIGINT, SIGTERM})
        if (std::signal(sig, onSignal) == SIG_IGN) std::signal(sig, SIG_IGN);  // an ignored signal stays ignored
    } else {
      mscale::removeTempPathsOnSignals();
    }
    // Every rank of a distributed run exits with the same code, whichever of them mpirun sees first.
    return mscale::cli::agreeOnExitCode(runCommand(c, argc, argv));
  }
  std::fprintf(stderr, "mscale: unknown command '%s'\n", cmd.c_str());
  usage(stderr);
  return 2;
}
