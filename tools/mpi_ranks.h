// The processes of a distributed run: engine::Ranks over MPI, for `mpirun -np N mscale analyze`
// (issue 17). The only place that includes MPI.
#pragma once
#include <functional>
#include <memory>

#include "mscale/engine/ranks.h"

namespace mscale::cli {

/// True when a launcher started this process as a rank of an MPI job (mpirun or mpiexec of
/// OpenMPI, srun with PMIx): the variables they set. Without them mscale never calls MPI_Init,
/// so a plain run starts as fast as before and needs no launcher or daemon.
bool launchedByMpi();

/// Joins the MPI job (MPI_Init_thread, MPI_THREAD_FUNNELED: only the main thread calls MPI);
/// the returned guard finalizes MPI when destroyed. Call once, from main.
std::shared_ptr<void> startRanks();

/// The ranks of this run, or null in a plain run.
std::shared_ptr<const engine::Ranks> programRanks();

/// True unless this is a rank other than 0 of a job of several ranks: that rank computes
/// tiles and says nothing, rank 0 speaks for the run.
bool speaksForRun();

/// The largest of the ranks' exit codes, on every rank (in a plain run: `code`).
int agreeOnExitCode(int code);

/// Runs `step` on rank 0 only (in a plain run: here), and makes every rank stop when it fails
/// (engine::agreeOn): for the steps a run takes once, such as claiming the output.
void onRootAgreed(const std::function<void()>& step);

}  // namespace mscale::cli
