// make_fuzz_seeds OUT SOURCE_DIR [DATA_DIR]: the seed corpus of every fuzz target, in
// OUT/<target>/. For the readers: a small tetrahedron-and-cloud written by mscale's own writers
// in every format and encoding (PLY ascii and both binaries with faces, PCD ascii, binary and
// LZF binary_compressed, LAS point formats 0-3 and 6, XYZ), hand-written OBJ, OFF, PTS and .conf
// files, and the first 16 KB of every file of ../shared/data (headers and their first records:
// the real variants, such as igea's tristrips, that no writer of mscale produces). Each reader
// seed starts with the byte that makes fuzz_scan_readers pick its format.
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_input.h"
#include "mscale/io/scan_writer.h"

namespace fs = std::filesystem;
using namespace mscale;

namespace {

std::string slurp(const fs::path& p, size_t limit = SIZE_MAX) {
  std::ifstream in(p, std::ios::binary);
  std::string s;
  char buf[4096];
  while (s.size() < limit) {
    in.read(buf, sizeof buf);
    if (in.gcount() <= 0) break;
    s.append(buf, size_t(in.gcount()));
  }
  if (s.size() > limit) s.resize(limit);
  return s;
}

void put(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

int formatIndex(const std::string& ext) {
  for (size_t i = 0; i < fuzz::kScanFormats; ++i)
    if (ext == fuzz::kScanExtensions[i]) return int(i);
  return -1;
}

/// A reader seed: the selector byte of the file's extension, then its bytes.
void putScan(const fs::path& dir, const std::string& name, const std::string& ext, const std::string& bytes) {
  const int f = formatIndex(ext);
  if (f >= 0) put(dir, name, std::string(1, char(f)) + bytes);
}

PointSet tetrahedron(bool withFaces) {
  PointSet s;
  s.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5, 0.5, 0.5, 0.25, 0.125, 0.0625};
  s.normals = {-1, 0, 0, 0, -1, 0, 0, 0, -1, 0.577f, 0.577f, 0.577f, 0, 0, 1, 1, 0, 0};
  s.attributes.push_back({"intensity", ScalarType::UInt16, {1, 2, 3, 4, 5, 6}});
  s.attributes.push_back({"red", ScalarType::UInt8, {255, 0, 0, 128, 7, 9}});
  if (withFaces) s.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return s;
}

io::ScanLayout layoutOf(const PointSet& s) {
  io::ScanLayout l;
  l.points = s.size();
  l.faces = s.faces.size();
  l.normals = s.hasNormals();
  for (const auto& a : s.attributes) l.attributes.emplace_back(a.name, a.type);
  l.comments = {"fuzz seed"};
  return l;
}

void written(const fs::path& dir, const fs::path& tmp, const std::string& name,
             const std::function<std::unique_ptr<io::ScanWriter>(const std::string&, const io::ScanLayout&)>& make,
             bool faces) {
  const PointSet s = tetrahedron(faces);
  const std::string ext = name.substr(name.rfind('.') + 1), path = (tmp / name).string();
  auto w = make(path, layoutOf(s));
  w->write(s);
  w->writeFaces(s.faces);
  w->close();
  putScan(dir, "writer-" + name, ext, slurp(path));
}

void readerSeeds(const fs::path& dir, const fs::path& tmp, const fs::path& data) {
  using io::PcdEncoding;
  using io::PlyEncoding;
  written(dir, tmp, "ascii.ply", [](auto& p, auto& l) { return io::createPlyWriter(p, l, PlyEncoding::Ascii); }, true);
  written(dir, tmp, "le.ply", [](auto& p, auto& l) { return io::createPlyWriter(p, l, PlyEncoding::BinaryLittleEndian, ScalarType::Float32); }, true);
  written(dir, tmp, "be.ply", [](auto& p, auto& l) { return io::createPlyWriter(p, l, PlyEncoding::BinaryBigEndian); }, true);
  written(dir, tmp, "ascii.pcd", [](auto& p, auto& l) { return io::createPcdWriter(p, l, PcdEncoding::Ascii); }, false);
  written(dir, tmp, "binary.pcd", [](auto& p, auto& l) { return io::createPcdWriter(p, l, PcdEncoding::Binary); }, false);
  written(dir, tmp, "lzf.pcd", [](auto& p, auto& l) { return io::createPcdWriter(p, l, PcdEncoding::BinaryCompressed); }, false);
  for (int format : {0, 1, 2, 3, 6}) {
    const double offset[3] = {-1, -2, 0.5};
    written(dir, tmp, "f" + std::to_string(format) + ".las",
            [format, &offset](auto& p, auto& l) { return io::createLasWriter(p, l, format, offset, 0.001); }, false);
  }
  written(dir, tmp, "cloud.xyz", [](auto& p, auto& l) { return io::createXyzWriter(p, l); }, false);

  putScan(dir, "hand.obj", "obj", "# tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nvt 0 0\nf 1/1/1 3/1/1 2/1/1\nf 1 2 4\nf -4 -1 -2\nf 2 3 4 1\n");
  putScan(dir, "hand.off", "off", "OFF\n# c\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n4 1 2 3 0\n");
  putScan(dir, "hand-noff.off", "off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  putScan(dir, "hand.pts", "pts", "3\n0 0 0 10 1 2 3\n1 0 0 20 4 5 6\n0 1 0 30 7 8 9\n");
  putScan(dir, "hand.xyz", "xyz", "0 0 0 0 0 1\n1,0,0,0,0,1\n0 1 0 0 0 1\nnan nan nan 0 0 1\n");
  putScan(dir, "hand.conf", "conf", "camera 0 0 0 0 0 0 1\nmesh missing.ply\nbmesh input.conf 0 0 0 0 0 0 1\n");
  if (data.empty() || !fs::is_directory(data)) return;
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(data))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::string ext = f.extension().string();
    if (!ext.empty()) ext.erase(0, 1);
    putScan(dir, "data-" + f.filename().string(), ext, slurp(f, 16384));
  }
}

void configSeeds(const fs::path& dir, const fs::path& source) {
  const char* tables[] = {"normals", "analyze", "salient"};  // fuzz_config.cpp's order
  for (int i = 0; i < 3; ++i) {
    const fs::path p = source / "configs" / (std::string(tables[i]) + ".toml");
    if (fs::exists(p)) put(dir, tables[i], std::string(1, char(i)) + slurp(p));
  }
}

void parserSeeds(const fs::path& dir) {
  const std::pair<int, std::string> seeds[] = {
      {0, "512M"}, {0, "1.5G"}, {0, "64kB"}, {1, "1,0.5,2"}, {1, "-1e-3,+4,0x1p3"}, {2, "0,0,1"},
      {3, "sphere:1,1,1,1.5"}, {3, "box:0,0,0,2,2,2"}, {3, "all"}, {4, "0\n5\n# comment\n63\n"},
      {5, "0.03,0.1"}, {6, "2x"}, {6, "0.01"}};
  int i = 0;
  for (const auto& [selector, text] : seeds) put(dir, "seed-" + std::to_string(i++), std::string(1, char(selector)) + text);
}

void storeSeeds(const fs::path& dir) {
  // The provider reads its choices from the bytes: all 0xff makes every dataset "right".
  for (int i = 0; i < 4; ++i) put(dir, "seed-" + std::to_string(i), std::string(size_t(256) << i, char(0xff - 0x11 * i)));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: make_fuzz_seeds OUT SOURCE_DIR [DATA_DIR]\n");
    return 2;
  }
  const fs::path out = argv[1], tmp = out / "tmp";
  fs::create_directories(tmp);
  readerSeeds(out / "fuzz_scan_readers", tmp, argc > 3 ? argv[3] : "");
  configSeeds(out / "fuzz_config", argv[2]);
  parserSeeds(out / "fuzz_option_parsers");
  storeSeeds(out / "fuzz_analysis_store");
  fs::remove_all(tmp);
  return 0;
}
