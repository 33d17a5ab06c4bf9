// The HDF5 store: chunked datasets written in pieces (hand-made shuffle + deflate chunks)
// read back equal through HDF5's own filter pipeline; `complete` and the .part protocol.
#include <gtest/gtest.h>

#include <cmath>

#include "mscale/core/error.h"
#include "mscale/io/hdf5_store.h"
#include "support/test_support.h"

using namespace mscale;

TEST(Hdf5Store, RowsInPiecesAcrossChunksReadBackEqual) {
  const auto dir = test::tempDir("h5");
  const uint64_t n = 200003;  // several 1 MiB chunks plus a partial edge chunk
  std::vector<double> pos(3 * n);
  std::vector<float> lev(n * 4 * 3);
  std::vector<uint8_t> st(n);
  for (uint64_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) pos[3 * i + size_t(k)] = std::sin(double(i) * 0.001 + k) * 1e6;
    for (int l = 0; l < 12; ++l) lev[12 * i + size_t(l)] = float(i % 977) * 0.5f - float(l);
    st[i] = uint8_t(i % 3);
  }
  {
    io::StoreWriter w(dir + "/a.h5", {"mscale test", "[x]\n", "in.ply", n});
    w.createDataset("/points/position", io::H5Type::Float64, {n, 3}, "positions", "m");
    w.createDataset("/multiscale/displacement", io::H5Type::Float32, {n, 4, 3}, "levels");
    w.createDataset("/points/status", io::H5Type::UInt8, {n}, "status");
    for (uint64_t r = 0; r < n;) {
      const uint64_t take = std::min<uint64_t>(n - r, 12345 + r % 7);
      w.writeRows("/points/position", r, take, &pos[3 * r]);
      w.writeRows("/multiscale/displacement", r, take, &lev[12 * r]);
      w.writeRows("/points/status", r, take, &st[r]);
      r += take;
    }
    EXPECT_TRUE(test::fileExists(dir + "/a.h5.part"));
    EXPECT_FALSE(test::fileExists(dir + "/a.h5"));
    w.commit();
  }
  EXPECT_FALSE(test::fileExists(dir + "/a.h5.part"));
  io::StoreReader r(dir + "/a.h5");
  EXPECT_EQ(r.intAttribute("/", "complete"), 1);
  EXPECT_EQ(r.stringAttribute("/", "format"), "mscale");
  EXPECT_EQ(r.stringAttribute("/", "input"), "in.ply");
  EXPECT_EQ(r.stringAttribute("/points/position", "units"), "m");
  EXPECT_EQ(r.dims("/multiscale/displacement"), (std::vector<uint64_t>{n, 4, 3}));
  EXPECT_EQ(r.readDouble("/points/position"), pos);
  EXPECT_EQ(r.readFloat("/multiscale/displacement"), lev);
  EXPECT_EQ(r.readUInt8("/points/status"), st);
  EXPECT_EQ(r.readDouble("/points/position", 199999, 4), std::vector<double>(pos.begin() + 3 * 199999, pos.end()));
}

TEST(Hdf5Store, UncommittedFilesVanishAndOrderIsEnforced) {
  const auto dir = test::tempDir("h5");
  {
    io::StoreWriter w(dir + "/b.h5", {"c", "", "in", 10});
    w.createDataset("/points/status", io::H5Type::UInt8, {10}, "s");
    const uint8_t v[10] = {0};
    EXPECT_THROW(w.writeRows("/points/status", 5, 5, v), IoError);
    w.writeRows("/points/status", 0, 4, v);
    EXPECT_THROW(w.commit(), IoError);  // 4 of 10 rows: not complete
  }
  EXPECT_FALSE(test::fileExists(dir + "/b.h5"));
  EXPECT_FALSE(test::fileExists(dir + "/b.h5.part"));
  EXPECT_THROW(io::StoreReader(dir + "/nope.h5"), InputError);
  test::writeText(dir + "/fake.h5", "not hdf5");
  EXPECT_THROW(io::StoreReader(dir + "/fake.h5"), InputError);
}
