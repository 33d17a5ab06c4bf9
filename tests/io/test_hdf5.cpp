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

#include <hdf5.h>

#include "mscale/io/store_attributes.h"

namespace {
/// The character set and variable-length flag of a string attribute, read with HDF5 itself.
std::pair<H5T_cset_t, bool> stringKind(const std::string& file, const char* object, const char* name) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t a = H5Aopen_by_name(f, object, name, H5P_DEFAULT, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  const std::pair<H5T_cset_t, bool> k = {H5Tget_cset(t), H5Tis_variable_str(t) > 0};
  H5Tclose(t);
  H5Aclose(a);
  H5Fclose(f);
  return k;
}
}  // namespace

TEST(Hdf5Store, StringAttributesAreVariableLengthUtf8AndOldFixedOnesStillRead) {
  const auto dir = test::tempDir("h5");
  const std::string text = "pertinence beta (seed 002 §4.2), ½ µm";
  {
    io::StoreWriter w(dir + "/u.h5", {"mscale test §", "[x]\n", "scan é.ply", 2});
    w.createDataset("/points/beta", io::H5Type::Float32, {2}, text, "µm");
    const float v[2] = {1, 2};
    w.writeRows("/points/beta", 0, 2, v);
    w.commit();
  }
  for (const auto& [object, name] : std::vector<std::pair<const char*, const char*>>{
           {"/", "command"}, {"/", "config"}, {"/", "input"}, {"/", "format"}, {"/points/beta", "description"}, {"/points/beta", "units"}}) {
    const auto kind = stringKind(dir + "/u.h5", object, name);
    EXPECT_EQ(kind.first, H5T_CSET_UTF8) << object << ":" << name;
    EXPECT_TRUE(kind.second) << object << ":" << name << " is variable-length (h5py reads str)";
  }
  io::StoreReader r(dir + "/u.h5");
  EXPECT_EQ(r.stringAttribute("/points/beta", "description"), text);
  EXPECT_EQ(r.stringAttribute("/points/beta", "units"), "µm");
  EXPECT_EQ(r.stringAttribute("/", "input"), "scan é.ply");
  EXPECT_EQ(r.stringAttribute("/", "command"), "mscale test §");

  // A fixed-length ASCII attribute, as files of earlier versions have.
  hid_t f = H5Fcreate((dir + "/old.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, 6);
  hid_t s = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(f, "format", t, s, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, t, "mscale");
  H5Aclose(a), H5Sclose(s), H5Tclose(t), H5Fclose(f);
  EXPECT_EQ(io::StoreReader(dir + "/old.h5").stringAttribute("/", "format"), "mscale");
}

TEST(Hdf5Store, EveryScanTypeIsStoredAsItselfAndGroupsKeepCreationOrder) {
  const auto dir = test::tempDir("h5");
  const ScalarType types[] = {ScalarType::Int8,  ScalarType::UInt8,  ScalarType::Int16,  ScalarType::UInt16, ScalarType::Int32,
                              ScalarType::UInt32, ScalarType::Int64, ScalarType::UInt64, ScalarType::Float32, ScalarType::Float64};
  const std::vector<double> values = {-3, 0, 7, 100, 120};
  {
    io::StoreWriter w(dir + "/t.h5", {"c", "", "in", 5});
    w.createGroup("/columns", "in creation order");
    for (ScalarType st : types) {
      const std::string d = std::string("/columns/z_") + plyTypeName(st);  // creation order differs from name order
      w.createDataset(d, io::h5TypeOf(st), {5}, "column");
      std::vector<unsigned char> buf(5 * scalarSize(st));
      for (size_t i = 0; i < 5; ++i) {
        const bool unsignedType = st == ScalarType::UInt8 || st == ScalarType::UInt16 || st == ScalarType::UInt32 || st == ScalarType::UInt64;
        storeScalar(&buf[i * scalarSize(st)], st, unsignedType ? std::fabs(values[i]) : values[i]);
      }
      w.writeRows(d, 0, 5, buf.data());
    }
    w.commit();
  }
  io::StoreReader r(dir + "/t.h5");
  std::vector<std::string> expected;
  for (ScalarType st : types) expected.push_back(std::string("z_") + plyTypeName(st));
  EXPECT_EQ(r.members("/columns"), expected);
  EXPECT_EQ(r.stringAttribute("/columns", "description"), "in creation order");
  for (ScalarType st : types) {
    const std::string d = std::string("/columns/z_") + plyTypeName(st);
    EXPECT_EQ(r.type(d), io::h5TypeOf(st)) << d;
    EXPECT_EQ(io::scalarTypeOf(r.type(d)), st) << d;
    EXPECT_EQ(r.readDouble(d)[2], 7.0) << d;
  }
  EXPECT_THROW(r.members("/nothing"), InputError);
}

TEST(StoreAttributes, ColumnsRoundTripInChunksAndFacesAreChecked) {
  const auto dir = test::tempDir("h5");
  const uint64_t n = 1000;
  std::vector<Attribute> in = {{"red", ScalarType::UInt8, {}},
                               {"intensity", ScalarType::UInt16, {}},
                               {"confidence", ScalarType::Float32, {}},
                               {"a/b", ScalarType::Int32, {}}};
  for (uint64_t i = 0; i < n; ++i) {
    in[0].values.push_back(double(i % 256));
    in[1].values.push_back(double(i * 61 % 65536));
    in[2].values.push_back(double(float(0.001 * double(i))));
    in[3].values.push_back(-double(i));
  }
  const std::vector<Triangle> faces = {{0, 1, 2}, {2, 1, 999}};
  io::AttributeColumns columns;
  for (const auto& a : in) columns.emplace_back(a.name, a.type);
  {
    io::StoreWriter w(dir + "/a.h5", {"c", "", "in.ply", n});
    io::createAttributeDatasets(w, columns, n, "in.ply");
    for (uint64_t r0 = 0; r0 < n; r0 += 300) {  // in chunks, as the writers of a streamed run do
      const uint64_t rows = std::min<uint64_t>(300, n - r0);
      std::vector<Attribute> part = in;
      for (auto& a : part) a.values = std::vector<double>(a.values.begin() + long(r0), a.values.begin() + long(r0 + rows));
      io::writeAttributeRows(w, columns, r0, rows, part);
    }
    io::writeMeshFaces(w, faces);
    w.commit();
  }
  io::StoreReader r(dir + "/a.h5");
  EXPECT_TRUE(r.has("/points/attributes/red"));
  EXPECT_TRUE(r.has("/points/attributes/a_b"));  // '/' cannot be in an HDF5 name
  EXPECT_EQ(r.type("/points/attributes/red"), io::H5Type::UInt8);
  EXPECT_EQ(r.type("/points/attributes/intensity"), io::H5Type::UInt16);
  EXPECT_EQ(r.stringAttribute("/points/attributes/red", "description"), "per-point attribute 'red' of in.ply, uint8 as on input");
  const auto back = io::readAttributes(r, dir + "/a.h5", n);
  ASSERT_EQ(back.size(), 4u);
  for (size_t a = 0; a < 3; ++a) {
    EXPECT_EQ(back[a].name, in[a].name);
    EXPECT_EQ(back[a].type, in[a].type);
    EXPECT_EQ(back[a].values, in[a].values) << in[a].name;
  }
  EXPECT_EQ(back[3].values, in[3].values);
  EXPECT_EQ(io::readMeshFaces(r, dir + "/a.h5", n), faces);
  try {
    io::readMeshFaces(r, dir + "/a.h5", 999);
    FAIL() << "a face index past the vertices must be refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/mesh/faces row 1: vertex index 999"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::readAttributes(r, dir + "/a.h5", n + 1), InputError);
}

TEST(StoreAttributes, FaceIndicesThatAreNotVertexNumbersAreRefused) {
  // fuzz_analysis_store: inf and 1e19 went through int64 for the message (undefined), and a
  // /mesh/faces of doubles with 1.5 was read as vertex 1.
  const auto dir = test::tempDir("faces");
  const double bad[] = {INFINITY, 1e19, 1.5, -1.0, NAN};
  for (size_t b = 0; b < 5; ++b) {
    const std::string path = dir + "/f" + std::to_string(b) + ".h5";
    {
      io::StoreWriter w(path, {"c", "", "in.ply", 3});
      w.createDataset("/mesh/faces", io::H5Type::Float64, {1, 3}, "faces");
      const double row[3] = {0, bad[b], 2};
      w.writeRows("/mesh/faces", 0, 1, row);
      w.commit();
    }
    io::StoreReader r(path);
    try {
      io::readMeshFaces(r, path, 3);
      FAIL() << bad[b] << " must be refused";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("/mesh/faces row 0: vertex index "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("is not one of the 3 vertices"), std::string::npos) << e.what();
    }
  }
}

namespace {
int g_printed = 0;
herr_t countingPrinter(hid_t, void* client) {
  ++*static_cast<int*>(client);
  return 0;
}
}  // namespace

TEST(Hdf5Store, TheCallersHdf5ErrorPrintingIsLeftAsItWas) {
  // An embedding program's state (h5py's, say): mscale silences HDF5 only inside its own calls.
  H5E_auto2_t func = nullptr;
  void* data = nullptr;
  ASSERT_GE(H5Eget_auto2(H5E_DEFAULT, &func, &data), 0);
  EXPECT_NE(func, nullptr) << "loading mscale turned HDF5's default printing off";
  const auto dir = test::tempDir("h5");
  {
    io::StoreWriter w(dir + "/a.h5", {"mscale test", "", "in.ply", 1});
    w.createDataset("/points/position", io::H5Type::Float64, {1, 3}, "positions");
    const double p[3] = {1, 2, 3};
    w.writeRows("/points/position", 0, 1, p);
    w.commit();
  }
  test::writeText(dir + "/not.h5", "not an HDF5 file\n");
  g_printed = 0;
  ASSERT_GE(H5Eset_auto2(H5E_DEFAULT, countingPrinter, &g_printed), 0);
  EXPECT_THROW(io::StoreReader{dir + "/not.h5"}, InputError);  // H5Fopen fails inside
  {
    const io::StoreReader r(dir + "/a.h5");
    EXPECT_THROW(r.readDouble("/no/such"), InputError);  // H5Dopen2 fails inside
    EXPECT_THROW(r.stringAttribute("/", "missing"), InputError);
  }
  EXPECT_EQ(g_printed, 0) << "mscale's own failing HDF5 calls reached the caller's printer";
  H5E_auto2_t after = nullptr;
  void* afterData = nullptr;
  ASSERT_GE(H5Eget_auto2(H5E_DEFAULT, &after, &afterData), 0);
  EXPECT_EQ(after, &countingPrinter);
  EXPECT_EQ(afterData, &g_printed);
  // The caller's own failing call still prints through its printer.
  const hid_t bad = H5Fopen((dir + "/not.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_LT(bad, 0);
  EXPECT_GT(g_printed, 0);
  H5Eset_auto2(H5E_DEFAULT, func, data);
}

namespace {

/// One writer of a shared output (issue 17), fed what a rank is fed: the rows of its
/// rowsToWrite() in blocks, through the same calls as one process. /scales has a row per
/// scale and /mesh/faces a row per face, as many as the points: neither is shared.
void writeShared(const std::string& path, io::ChunkShare share, const std::vector<double>& pos,
                 const std::vector<float>& lev, const std::vector<int64_t>& faces) {
  const uint64_t n = pos.size() / 3;
  io::StoreWriter w(path, {"c", "", "in", n}, std::move(share));
  w.createDataset("/points/position", io::H5Type::Float64, {n, 3}, "positions", "", io::RowsAre::Points);
  w.createDataset("/multiscale/displacement", io::H5Type::Float32, {n, 4, 3}, "levels", "", io::RowsAre::Points);
  w.createDataset("/mesh/faces", io::H5Type::Int64, {n, 3}, "faces");
  w.writeRows("/mesh/faces", 0, n, faces.data());
  w.setIntAttribute("/points/position", "x", 7);
  const auto [first, end] = w.rowsToWrite();
  for (uint64_t r = first; r < end;) {
    const uint64_t take = std::min<uint64_t>(end - r, 5000);
    w.writeRows("/points/position", r, take, &pos[3 * r]);
    w.writeRows("/multiscale/displacement", r, take, &lev[12 * r]);
    r += take;
  }
  w.commit();
}

}  // namespace

TEST(Hdf5Store, ASharedOutputHasTheDatasetsOfOneProcessBitForBit) {
  const auto dir = test::tempDir("h5share");
  const uint64_t n = 150001;  // several chunks of each dataset per rank, and a partial edge chunk
  std::vector<double> pos(3 * n);
  std::vector<float> lev(12 * n);
  std::vector<int64_t> faces(3 * n);
  for (uint64_t i = 0; i < 3 * n; ++i) pos[i] = std::cos(double(i) * 0.0007) * 1e5, faces[i] = int64_t(i % n);
  for (uint64_t i = 0; i < 12 * n; ++i) lev[i] = float(i % 1013) * 0.25f;
  writeShared(dir + "/one.h5", {}, pos, lev, faces);

  // Three ranks, run one after another: ranks 1 and 2 write their shards before rank 0 waits.
  const int ranks = 3;
  int waited = 0;
  auto share = [&](int rank) {
    io::ChunkShare s;
    s.rank = rank;
    s.pointRows = n;
    for (int r = 0; r <= ranks; ++r) s.firstRow.push_back(n * uint64_t(r) / ranks);
    s.shardPath = [&](int r) { return dir + "/chunks." + std::to_string(r) + ".bin"; };
    s.awaitShards = [&] { ++waited; };
    return s;
  };
  for (int r : {1, 2}) writeShared(dir + "/shared.h5", share(r), pos, lev, faces);
  EXPECT_FALSE(test::fileExists(dir + "/shared.h5.part"));  // a rank other than 0 makes no HDF5 file
  EXPECT_FALSE(test::fileExists(dir + "/shared.h5"));
  writeShared(dir + "/shared.h5", share(0), pos, lev, faces);
  EXPECT_EQ(waited, 1);

  io::StoreReader a(dir + "/one.h5"), b(dir + "/shared.h5");
  EXPECT_EQ(b.intAttribute("/", "complete"), 1);
  EXPECT_EQ(b.intAttribute("/points/position", "x"), 7);
  EXPECT_EQ(b.readDouble("/points/position"), pos);
  EXPECT_EQ(b.readFloat("/multiscale/displacement"), lev);
  EXPECT_EQ(b.readDouble("/mesh/faces"), a.readDouble("/mesh/faces"));

  // A shard that lacks a chunk is an error naming the chunk, never a hole read as zeros.
  const std::string index = dir + "/chunks.2.bin.index";
  const std::string text = test::readText(index);
  test::writeText(index, text.substr(0, text.rfind('\n', text.size() - 2) + 1));  // drop the last line
  try {
    writeShared(dir + "/broken.h5", share(0), pos, lev, faces);
    FAIL() << "a missing chunk was not noticed";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no rank's shard holds chunk"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(test::fileExists(dir + "/broken.h5"));
}

#include <zlib.h>

#include <random>

namespace {
/// HDF5's shuffle of a chunk's rows: byte b of element i to plane b.
std::vector<unsigned char> shuffled(const void* data, size_t bytes, size_t elem) {
  const auto* in = static_cast<const unsigned char*>(data);
  const size_t n = bytes / elem;
  std::vector<unsigned char> out(bytes);
  for (size_t i = 0; i < n; ++i)
    for (size_t b = 0; b < elem; ++b) out[b * n + i] = in[i * elem + b];
  return out;
}

/// Every chunk of `name` as stored, decoded by zlib (not HDF5: a second inflater, which also
/// checks the Adler-32), must be the shuffle of the rows it holds, the edge chunk's padding zero.
/// Returns the stored bytes of all chunks.
size_t checkChunksWithZlib(const std::string& file, const char* name, const void* rows, size_t rowCount, size_t elem) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  hid_t plist = H5Dget_create_plist(d);
  hsize_t chunkRows = 0;
  H5Pget_chunk(plist, 1, &chunkRows);
  H5Pclose(plist);
  hid_t space = H5Dget_space(d);
  hsize_t chunks = 0;
  H5Dget_num_chunks(d, space, &chunks);
  size_t stored = 0;
  for (hsize_t c = 0; c < chunks; ++c) {
    hsize_t offset = 0, size = 0;
    unsigned mask = 0;
    haddr_t addr = 0;
    H5Dget_chunk_info(d, space, c, &offset, &mask, &addr, &size);
    std::vector<unsigned char> raw(size);
    uint32_t filters = 0;
    H5Dread_chunk(d, H5P_DEFAULT, &offset, &filters, raw.data());
    EXPECT_EQ(filters, 0u) << "chunk " << c << ": every filter applied";
    std::vector<unsigned char> rowsOfChunk(size_t(chunkRows) * elem, 0);
    const size_t have = std::min<size_t>(size_t(chunkRows), rowCount - size_t(offset));
    std::memcpy(rowsOfChunk.data(), static_cast<const unsigned char*>(rows) + size_t(offset) * elem, have * elem);
    const std::vector<unsigned char> expect = shuffled(rowsOfChunk.data(), rowsOfChunk.size(), elem);
    std::vector<unsigned char> got(expect.size() + 16);
    uLongf gotBytes = got.size();
    EXPECT_EQ(uncompress(got.data(), &gotBytes, raw.data(), uLong(raw.size())), Z_OK) << name << " chunk " << c;
    got.resize(gotBytes);
    EXPECT_TRUE(got == expect) << name << " chunk " << c;
    stored += size_t(size);
  }
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return stored;
}
}  // namespace

// hdf5_store.cpp: the leading byte planes that do not deflate (the noise of low-order bytes)
// go into the zlib stream as stored blocks, the rest is deflated. What HDF5 reads back and what
// zlib decodes must both be the rows; the sizes say which planes were deflated.
TEST(Hdf5Store, NoisyLowBytePlanesAreStoredAndTheStreamStillDecodesToTheRows) {
  const auto dir = test::tempDir("h5");
  const uint64_t n = 300001;  // 131,072 rows a chunk of float64: two chunks and a padded edge
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(1.0, 2.0);
  std::vector<double> mantissas(n);   // random 52-bit mantissas, one exponent: 6 noise planes
  std::vector<uint32_t> noise(n);     // every plane noise: stored blocks only
  std::vector<float> smooth(n);       // no noise at all: libdeflate's own stream
  std::vector<uint8_t> status(n);     // one plane, deflated whole
  std::vector<uint16_t> halves(n);    // two planes: the low one noise, the high one a ramp
  const std::vector<double> tiny = {1.25, -3.5, 1e300, 0.1, 7};  // planes of 5 bytes: shorter than a probe
  for (uint64_t i = 0; i < n; ++i) {
    mantissas[i] = unit(rng);
    noise[i] = uint32_t(rng());
    smooth[i] = float(i % 977) * 0.25f;
    status[i] = uint8_t(i % 3);
    halves[i] = uint16_t((i / 4096) << 8 | (rng() & 0xff));
  }
  const std::string file = dir + "/p.h5";
  {
    io::StoreWriter w(file, {"mscale test", "", "in.ply", n});
    w.createDataset("/a/mantissas", io::H5Type::Float64, {n}, "");
    w.createDataset("/a/noise", io::H5Type::UInt32, {n}, "");
    w.createDataset("/a/smooth", io::H5Type::Float32, {n}, "");
    w.createDataset("/a/status", io::H5Type::UInt8, {n}, "");
    w.createDataset("/a/halves", io::H5Type::UInt16, {n}, "");
    w.createDataset("/a/tiny", io::H5Type::Float64, {tiny.size()}, "");
    w.writeRows("/a/halves", 0, n, halves.data());
    w.writeRows("/a/tiny", 0, tiny.size(), tiny.data());
    w.writeRows("/a/mantissas", 0, n, mantissas.data());
    w.writeRows("/a/noise", 0, n, noise.data());
    w.writeRows("/a/smooth", 0, n, smooth.data());
    w.writeRows("/a/status", 0, n, status.data());
    w.commit();
  }
  io::StoreReader r(file);
  EXPECT_EQ(r.readDouble("/a/mantissas"), mantissas);
  const std::vector<float> back = r.readFloat("/a/smooth");
  EXPECT_EQ(back, smooth);
  EXPECT_EQ(r.readUInt8("/a/status"), status);

  const double raw64 = 8.0 * double(n), raw32 = 4.0 * double(n);
  const size_t mant = checkChunksWithZlib(file, "/a/mantissas", mantissas.data(), n, 8);
  // Six of eight planes stored (75% of the rows' bytes), the seventh (4 random bits) about
  // half, the sign and exponent nearly nothing; the edge chunk's zeros deflate in every plane.
  EXPECT_GT(double(mant), 0.75 * raw64);
  EXPECT_LT(double(mant), 0.85 * raw64);
  const size_t all = checkChunksWithZlib(file, "/a/noise", noise.data(), n, 4);
  EXPECT_GT(double(all), 0.999 * raw32);  // nothing to gain, and nothing lost either
  EXPECT_LT(double(all), 1.001 * raw32 + 1024);
  EXPECT_LT(double(checkChunksWithZlib(file, "/a/smooth", smooth.data(), n, 4)), 0.1 * raw32);
  EXPECT_LT(double(checkChunksWithZlib(file, "/a/status", status.data(), n, 1)), 0.05 * double(n));
  const size_t half = checkChunksWithZlib(file, "/a/halves", halves.data(), n, 2);
  EXPECT_GT(double(half), 0.5 * 2 * double(n));  // the noise plane, stored
  EXPECT_LT(double(half), 0.55 * 2 * double(n));  // and the ramp, deflated to little
  checkChunksWithZlib(file, "/a/tiny", tiny.data(), tiny.size(), 8);
  EXPECT_EQ(r.readDouble("/a/tiny"), tiny);
}
