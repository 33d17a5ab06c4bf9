#include "mpi_ranks.h"

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <thread>
#include <string>
#include <vector>

#include "mscale/core/error.h"

namespace mscale::cli {

namespace {

/// Waits for a nonblocking collective, sleeping between tests: a rank that finished its tiles
/// (or waits for rank 0 to write the output) must not spin on a core another rank computes on.
void waitIdly(MPI_Request& request) {
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

/// MPI_COMM_WORLD, as the engine's ranks. Counts above 2^31 bytes do not occur: the largest
/// message is the spill index, 16 bytes per block.
class MpiRanks final : public engine::Ranks {
 public:
  MpiRanks() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void broadcast(std::string& bytes) const override {
    uint64_t n = bytes.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    bytes.resize(size_t(n));
    MPI_Bcast(bytes.data(), int(n), MPI_BYTE, 0, MPI_COMM_WORLD);
  }
  std::vector<std::string> allGather(const std::string& mine) const override {
    const int n = int(mine.size());
    std::vector<int> counts(static_cast<size_t>(size_)), offsets(static_cast<size_t>(size_));
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    int64_t total = 0;
    for (int r = 0; r < size_; ++r) offsets[size_t(r)] = int(total), total += counts[size_t(r)];
    if (total > INT32_MAX) throw IoError("", "MPI: the spill index is larger than 2 GB; give a larger --tile-points");
    std::string all(size_t(total), '\0');
    MPI_Allgatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, MPI_COMM_WORLD);
    std::vector<std::string> out(static_cast<size_t>(size_));
    for (int r = 0; r < size_; ++r) out[size_t(r)] = all.substr(size_t(offsets[size_t(r)]), size_t(counts[size_t(r)]));
    return out;
  }
  int maxOver(int value) const override {
    int worst = 0;
    MPI_Request request;
    MPI_Iallreduce(&value, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD, &request);
    waitIdly(request);
    return worst;
  }

 private:
  int rank_ = 0, size_ = 1;
};

std::shared_ptr<const engine::Ranks> g_ranks;

}  // namespace

bool launchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "OMPI_COMM_WORLD_RANK"})
    if (std::getenv(name)) return true;
  // Started as one of several tasks by a launcher OpenMPI cannot join (MPICH's hydra, srun
  // without PMIx): each task would run the whole job alone, on the same output. Refused.
  const auto several = [](const char* name) {
    const char* v = std::getenv(name);
    return v && std::atol(v) > 1;
  };
  if (several("PMI_SIZE") || (std::getenv("SLURM_PROCID") && several("SLURM_NTASKS")))
    throw UsageError("this process is one of several tasks of a launcher that OpenMPI cannot join "
                     "(PMI_SIZE or SLURM_NTASKS > 1 without PMIx): start mscale with OpenMPI's mpirun, or srun --mpi=pmix");
  return false;
}

std::shared_ptr<void> startRanks() {
  int provided = 0;
  if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw IoError("", "MPI: cannot join the job the launcher started");
  g_ranks = std::make_shared<MpiRanks>();
  return std::shared_ptr<void>(nullptr, [](void*) {
    g_ranks.reset();
    // The other ranks wait here while rank 0 writes the output.
    MPI_Request request;
    MPI_Ibarrier(MPI_COMM_WORLD, &request);
    waitIdly(request);
    MPI_Finalize();
  });
}

std::shared_ptr<const engine::Ranks> programRanks() { return g_ranks; }

bool speaksForRun() { return !g_ranks || g_ranks->root(); }

int agreeOnExitCode(int code) {
  return g_ranks && g_ranks->size() > 1 ? g_ranks->maxOver(code) : code;
}

void onRootAgreed(const std::function<void()>& step) {
  if (!g_ranks || g_ranks->size() == 1) return step();
  engine::agreeOn(*g_ranks, [&] {
    if (g_ranks->root()) step();
  });
}

}  // namespace mscale::cli
