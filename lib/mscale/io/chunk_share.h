// How the ranks of a distributed run share the compression of one HDF5 output (issue 17): what
// the engine hands the store writer, without the writer itself (engine::Job::chunkShare).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mscale::io {

/// How the ranks of a distributed run share the compression of one output (issue 17). Each
/// chunk of a per-point dataset is compressed by the rank whose rows hold the chunk's first
/// row, rank 0 included; the others write theirs into shard files, and rank 0 then writes them
/// into the one output, after its own, dataset by dataset. The datasets are the same, bit for
/// bit, as one process's: a chunk is compressed from the same rows by the same code wherever
/// it is. Only where the chunks lie in the file differs. The other datasets are rank 0's.
struct ChunkShare {
  int rank = 0;
  uint64_t pointRows = 0;
  /// Rank r's rows are [firstRow[r], firstRow[r + 1]); firstRow.back() == pointRows.
  std::vector<uint64_t> firstRow;
  std::function<std::string(int rank)> shardPath;
  /// Called by rank 0 once, at commit, before it copies the other ranks' chunks: returns when
  /// every rank has written its shard. An agreement of the run: it throws when a rank failed.
  std::function<void()> awaitShards;
  int ranks() const { return firstRow.empty() ? 1 : int(firstRow.size()) - 1; }
};

}  // namespace mscale::io
