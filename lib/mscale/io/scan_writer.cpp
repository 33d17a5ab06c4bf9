#include "mscale/io/scan_writer.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "mscale/core/error.h"
#include "mscale/core/signal_cleanup.h"
#include "mscale/io/lzf.h"

namespace mscale::io {
namespace {

/// The name an error about the file at `path` gives: an AtomicFile's "OUT.part" is reported as
/// the output OUT the user named, with the temporary name in the message.
std::string reportedName(const std::string& path) {
  const std::string tail = ".part";
  const bool temp = path.size() > tail.size() && path.compare(path.size() - tail.size(), tail.size(), tail) == 0;
  return temp ? path.substr(0, path.size() - tail.size()) : path;
}

class File {
 public:
  explicit File(const std::string& path, const char* mode = "wb") : path_(path) {
    f_ = std::fopen(path.c_str(), mode);
    if (!f_) throw IoError(path, std::string("cannot create: ") + std::strerror(errno));
    std::setvbuf(f_, nullptr, _IOFBF, 1 << 20);
  }
  ~File() {
    if (f_) std::fclose(f_);
  }
  void put(const void* p, size_t n) {
    if (n && std::fwrite(p, 1, n, f_) != n) fail(errno);
  }
  void put(const std::string& s) { put(s.data(), s.size()); }
  /// Flushes and closes, and fails if either did: fclose writes what is still buffered, and
  /// a file system may report ENOSPC or EFBIG only then.
  void close() {
    if (!f_) return;
    errno = 0;
    bool bad = std::fflush(f_) != 0 || std::ferror(f_);
    int err = errno;
    if (std::fclose(f_) != 0 && !bad) {
      bad = true;
      err = errno;
    }
    f_ = nullptr;
    if (bad) fail(err);
  }
  [[noreturn]] void fail(int err) const {
    const std::string what = err ? std::strerror(err) : "I/O error";
    throw IoError(reportedName(path_), (reportedName(path_) == path_ ? "write failed: " : "write failed (" + path_ + "): ") + what);
  }
  FILE* raw() { return f_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  FILE* f_ = nullptr;
};

void checkChunk(const std::string& path, const ScanLayout& l, const PointSet& c) {
  if (l.normals && !c.hasNormals()) throw IoError(path, "writer expects normals");
  if (c.attributes.size() < l.attributes.size()) throw IoError(path, "writer expects more attribute columns");
}

std::string fmtDouble(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// ------------------------------------------------------------------------------------- PLY
/// PLY has no 64-bit integer type (readers, mscale's too, refuse "int64"): such attributes (a
/// PCD's 8-byte I or U fields) are written as double, exact up to 2^53.
ScalarType plyStorable(ScalarType t) {
  return t == ScalarType::Int64 || t == ScalarType::UInt64 ? ScalarType::Float64 : t;
}

class PlyWriter final : public ScanWriter {
 public:
  PlyWriter(const std::string& path, const ScanLayout& l, PlyEncoding e, ScalarType pos)
      : file_(path), layout_(l), enc_(e), pos_(pos) {
    for (auto& a : layout_.attributes) a.second = plyStorable(a.second);
    std::string h = "ply\nformat ";
    h += e == PlyEncoding::Ascii ? "ascii" : e == PlyEncoding::BinaryBigEndian ? "binary_big_endian" : "binary_little_endian";
    h += " 1.0\ncomment written by mscale " MSCALE_VERSION "\n";
    for (std::string c : l.comments) {  // a line break in a comment would end the header line
      std::replace(c.begin(), c.end(), '\n', ' ');
      std::replace(c.begin(), c.end(), '\r', ' ');
      h += "comment " + c + "\n";
    }
    h += "element vertex " + std::to_string(l.points) + "\n";
    for (const char* n : {"x", "y", "z"}) h += std::string("property ") + plyTypeName(pos) + " " + n + "\n";
    if (l.normals)
      for (const char* n : {"nx", "ny", "nz"}) h += std::string("property float ") + n + "\n";
    for (const auto& a : layout_.attributes) h += std::string("property ") + plyTypeName(a.second) + " " + a.first + "\n";
    if (l.faces) h += "element face " + std::to_string(l.faces) + "\nproperty list uchar int vertex_indices\n";
    h += "end_header\n";
    file_.put(h);
  }

  void write(const PointSet& c) override {
    checkChunk(file_.path(), layout_, c);
    std::vector<unsigned char> rec;
    std::string line;
    for (size_t i = 0; i < c.size(); ++i) {
      if (enc_ == PlyEncoding::Ascii) {
        line.clear();
        for (int k = 0; k < 3; ++k) line += fmtDouble(pos_ == ScalarType::Float32 ? double(float(c.position(i)[k])) : c.position(i)[k]) + " ";
        if (layout_.normals)
          for (int k = 0; k < 3; ++k) line += fmtDouble(c.normal(i)[k]) + " ";
        for (size_t a = 0; a < layout_.attributes.size(); ++a) line += fmtDouble(c.attributes[a].values[i]) + " ";
        line.back() = '\n';
        file_.put(line);
        continue;
      }
      rec.clear();
      for (int k = 0; k < 3; ++k) add(rec, pos_, c.position(i)[k]);
      if (layout_.normals)
        for (int k = 0; k < 3; ++k) add(rec, ScalarType::Float32, c.normal(i)[k]);
      for (size_t a = 0; a < layout_.attributes.size(); ++a) add(rec, layout_.attributes[a].second, c.attributes[a].values[i]);
      file_.put(rec.data(), rec.size());
    }
    written_ += c.size();
  }

  void writeFaces(const std::vector<Triangle>& faces) override {
    std::vector<unsigned char> rec;
    for (const auto& t : faces) {
      if (enc_ == PlyEncoding::Ascii) {
        file_.put("3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n");
        continue;
      }
      rec.clear();
      add(rec, ScalarType::UInt8, 3);
      for (uint32_t v : t) add(rec, ScalarType::Int32, double(v));
      file_.put(rec.data(), rec.size());
    }
    facesWritten_ += faces.size();
  }

  void close() override {
    if (written_ != layout_.points || facesWritten_ != layout_.faces)
      throw IoError(file_.path(), "wrote " + std::to_string(written_) + " points and " + std::to_string(facesWritten_) +
                                      " faces, the header announces " + std::to_string(layout_.points) + " and " +
                                      std::to_string(layout_.faces));
    file_.close();
  }

 private:
  void add(std::vector<unsigned char>& rec, ScalarType t, double v) {
    unsigned char b[8];
    storeScalar(b, t, v);
    const size_t n = scalarSize(t);
    if (enc_ == PlyEncoding::BinaryBigEndian) std::reverse(b, b + n);
    rec.insert(rec.end(), b, b + n);
  }

  File file_;
  ScanLayout layout_;
  PlyEncoding enc_;
  ScalarType pos_;
  uint64_t written_ = 0, facesWritten_ = 0;
};

// ------------------------------------------------------------------------------------- PCD
char pcdType(ScalarType t) {
  switch (t) {
    case ScalarType::Float32: case ScalarType::Float64: return 'F';
    case ScalarType::Int8: case ScalarType::Int16: case ScalarType::Int32: case ScalarType::Int64: return 'I';
    default: return 'U';
  }
}

class PcdWriter final : public ScanWriter {
 public:
  PcdWriter(const std::string& path, const ScanLayout& l, PcdEncoding e) : file_(path), layout_(l), enc_(e) {
    cols_ = {{"x", ScalarType::Float32}, {"y", ScalarType::Float32}, {"z", ScalarType::Float32}};
    if (l.normals) {
      cols_.push_back({"normal_x", ScalarType::Float32});
      cols_.push_back({"normal_y", ScalarType::Float32});
      cols_.push_back({"normal_z", ScalarType::Float32});
    }
    for (const auto& a : l.attributes) cols_.push_back(a);
    std::string h = "# .PCD v0.7 - written by mscale\nVERSION 0.7\nFIELDS";
    for (const auto& c : cols_) h += " " + c.first;
    h += "\nSIZE";
    for (const auto& c : cols_) h += " " + std::to_string(scalarSize(c.second));
    h += "\nTYPE";
    for (const auto& c : cols_) h += std::string(" ") + pcdType(c.second);
    h += "\nCOUNT";
    for (size_t i = 0; i < cols_.size(); ++i) h += " 1";
    h += "\nWIDTH " + std::to_string(l.points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(l.points) +
         "\nDATA " + (e == PcdEncoding::Ascii ? "ascii" : e == PcdEncoding::Binary ? "binary" : "binary_compressed") + "\n";
    file_.put(h);
    for (const auto& c : cols_) recordSize_ += scalarSize(c.second);
  }

  void write(const PointSet& c) override {
    checkChunk(file_.path(), layout_, c);
    std::vector<double> v(cols_.size());
    std::vector<unsigned char> rec(recordSize_);
    for (size_t i = 0; i < c.size(); ++i) {
      size_t k = 0;
      for (int d = 0; d < 3; ++d) v[k++] = c.position(i)[d];
      if (layout_.normals)
        for (int d = 0; d < 3; ++d) v[k++] = c.normal(i)[d];
      for (size_t a = 0; a < layout_.attributes.size(); ++a) v[k++] = c.attributes[a].values[i];
      if (enc_ == PcdEncoding::Ascii) {
        std::string line;
        for (size_t j = 0; j < v.size(); ++j)
          line += (j ? " " : "") + fmtDouble(cols_[j].second == ScalarType::Float32 ? double(float(v[j])) : v[j]);
        file_.put(line + "\n");
        continue;
      }
      size_t off = 0;
      for (size_t j = 0; j < v.size(); ++j) {
        storeScalar(rec.data() + off, cols_[j].second, v[j]);
        off += scalarSize(cols_[j].second);
      }
      if (enc_ == PcdEncoding::Binary) file_.put(rec.data(), rec.size());
      else soa_.push_back(rec);
    }
    written_ += c.size();
  }

  void close() override {
    if (written_ != layout_.points)
      throw IoError(file_.path(), "wrote " + std::to_string(written_) + " points, header announces " + std::to_string(layout_.points));
    if (enc_ == PcdEncoding::BinaryCompressed) {
      std::vector<unsigned char> plain(recordSize_ * soa_.size());
      size_t fieldStart = 0, off = 0;
      for (const auto& col : cols_) {
        const size_t s = scalarSize(col.second);
        for (size_t i = 0; i < soa_.size(); ++i) std::memcpy(&plain[fieldStart + i * s], &soa_[i][off], s);
        fieldStart += s * soa_.size();
        off += s;
      }
      auto packed = lzfStoreLiterals(plain.data(), plain.size());
      uint32_t sizes[2] = {uint32_t(packed.size()), uint32_t(plain.size())};
      file_.put(sizes, 8);
      file_.put(packed.data(), packed.size());
    }
    file_.close();
  }

 private:
  File file_;
  ScanLayout layout_;
  PcdEncoding enc_;
  std::vector<std::pair<std::string, ScalarType>> cols_;
  size_t recordSize_ = 0;
  uint64_t written_ = 0;
  std::vector<std::vector<unsigned char>> soa_;
};

// ------------------------------------------------------------------------------------- LAS
constexpr uint16_t kLasSize[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

class LasWriter final : public ScanWriter {
 public:
  LasWriter(const std::string& path, const ScanLayout& l, int format, const double offset[3], double scale)
      : file_(path), layout_(l), format_(format), scale_(scale) {
    if (format < 0 || format > 10) throw UsageError("LAS point format must be 0..10");
    for (int k = 0; k < 3; ++k) offset_[k] = offset[k];
    unsigned char h[375] = {0};
    std::memcpy(h, "LASF", 4);
    h[24] = 1;
    h[25] = format > 3 ? 4 : 2;
    const uint16_t hs = format > 3 ? 375 : 227;
    std::memcpy(h + 26, "mscale", 6);
    std::memcpy(h + 58, "mscale " MSCALE_VERSION, std::strlen("mscale " MSCALE_VERSION));
    std::memcpy(h + 94, &hs, 2);
    const uint32_t off = hs;
    std::memcpy(h + 96, &off, 4);
    h[104] = uint8_t(format);
    std::memcpy(h + 105, &kLasSize[format], 2);
    const uint32_t legacy = format <= 5 && l.points <= UINT32_MAX ? uint32_t(l.points) : 0;
    std::memcpy(h + 107, &legacy, 4);
    for (int k = 0; k < 3; ++k) {
      std::memcpy(h + 131 + 8 * k, &scale_, 8);
      std::memcpy(h + 155 + 8 * k, &offset_[k], 8);
    }
    if (hs == 375) {
      const uint64_t ext = l.points;
      std::memcpy(h + 247, &ext, 8);
    }
    headerSize_ = hs;
    file_.put(h, hs);
    for (size_t a = 0; a < l.attributes.size(); ++a) slot_[l.attributes[a].first] = a;
  }

  void write(const PointSet& c) override {
    std::vector<unsigned char> rec(kLasSize[format_]);
    for (size_t i = 0; i < c.size(); ++i) {
      std::fill(rec.begin(), rec.end(), 0);
      for (int k = 0; k < 3; ++k) {
        const double q = std::nearbyint((c.position(i)[k] - offset_[k]) / scale_);
        if (!(std::fabs(q) < 2147483647.0)) throw IoError(file_.path(), "coordinate does not fit the LAS scale/offset");
        const int32_t v = int32_t(q);
        std::memcpy(&rec[4 * size_t(k)], &v, 4);
        bounds_.extend(c.position(i));
      }
      auto attr = [&](const char* n, double dflt = 0) {
        auto it = slot_.find(n);
        return it == slot_.end() ? dflt : c.attributes[it->second].values[i];
      };
      storeScalar(&rec[12], ScalarType::UInt16, attr("intensity"));
      const bool legacy = format_ <= 5;
      if (legacy) {
        rec[14] = uint8_t((int(attr("return_number", 1)) & 7) | ((int(attr("number_of_returns", 1)) & 7) << 3));
        rec[15] = uint8_t(int(attr("classification")) & 0x1f);
        storeScalar(&rec[18], ScalarType::UInt16, attr("point_source_id"));
      } else {
        rec[14] = uint8_t((int(attr("return_number", 1)) & 15) | ((int(attr("number_of_returns", 1)) & 15) << 4));
        rec[16] = uint8_t(attr("classification"));
        storeScalar(&rec[20], ScalarType::UInt16, attr("point_source_id"));
      }
      const bool gps = format_ == 1 || format_ >= 3;
      const bool rgb = format_ == 2 || format_ == 3 || format_ == 5 || format_ == 7 || format_ == 8 || format_ == 10;
      if (gps) storeScalar(&rec[legacy ? 20 : 22], ScalarType::Float64, attr("gps_time"));
      const size_t rgbAt = legacy ? (format_ == 2 ? 20 : 28) : 30;
      if (rgb) {
        storeScalar(&rec[rgbAt], ScalarType::UInt16, attr("red"));
        storeScalar(&rec[rgbAt + 2], ScalarType::UInt16, attr("green"));
        storeScalar(&rec[rgbAt + 4], ScalarType::UInt16, attr("blue"));
      }
      if (format_ == 8 || format_ == 10) storeScalar(&rec[rgbAt + 6], ScalarType::UInt16, attr("nir"));
      file_.put(rec.data(), rec.size());
    }
    written_ += c.size();
  }

  void close() override {
    if (written_ != layout_.points)
      throw IoError(file_.path(), "wrote " + std::to_string(written_) + " points, header announces " + std::to_string(layout_.points));
    // Bounds go in the header (max x, min x, max y, ...), written last.
    double b[6] = {bounds_.max[0], bounds_.min[0], bounds_.max[1], bounds_.min[1], bounds_.max[2], bounds_.min[2]};
    if (bounds_.empty()) std::fill(b, b + 6, 0.0);
    // fseek flushes the buffer: a write that fails there is a write failure, not a seek one.
    if (std::fflush(file_.raw()) != 0) file_.fail(errno);
    if (std::fseek(file_.raw(), 179, SEEK_SET) != 0) throw IoError(file_.path(), "seek failed");
    file_.put(b, sizeof b);
    file_.close();
  }

 private:
  File file_;
  ScanLayout layout_;
  int format_;
  double offset_[3], scale_;
  uint16_t headerSize_ = 0;
  Bounds3 bounds_;
  uint64_t written_ = 0;
  std::map<std::string, size_t> slot_;
};

// ------------------------------------------------------------------------------------- XYZ
class XyzWriter final : public ScanWriter {
 public:
  XyzWriter(const std::string& path, const ScanLayout& l) : file_(path), layout_(l) {}
  void write(const PointSet& c) override {
    checkChunk(file_.path(), layout_, c);
    std::string line;
    for (size_t i = 0; i < c.size(); ++i) {
      line.clear();
      for (int k = 0; k < 3; ++k) line += fmtDouble(c.position(i)[k]) + " ";
      if (layout_.normals)
        for (int k = 0; k < 3; ++k) line += fmtDouble(c.normal(i)[k]) + " ";
      for (size_t a = 0; a < layout_.attributes.size(); ++a) line += fmtDouble(c.attributes[a].values[i]) + " ";
      line.back() = '\n';
      file_.put(line);
    }
    written_ += c.size();
  }
  void close() override { file_.close(); }

 private:
  File file_;
  ScanLayout layout_;
  uint64_t written_ = 0;
};

std::string extensionOf(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return e;
}

}  // namespace

std::unique_ptr<ScanWriter> createPlyWriter(const std::string& path, const ScanLayout& layout, PlyEncoding e,
                                            ScalarType positionType) {
  return std::make_unique<PlyWriter>(path, layout, e, positionType);
}
std::unique_ptr<ScanWriter> createPcdWriter(const std::string& path, const ScanLayout& layout, PcdEncoding e) {
  return std::make_unique<PcdWriter>(path, layout, e);
}
std::unique_ptr<ScanWriter> createLasWriter(const std::string& path, const ScanLayout& layout, int pointFormat,
                                            const double offset[3], double scale) {
  return std::make_unique<LasWriter>(path, layout, pointFormat, offset, scale);
}
std::unique_ptr<ScanWriter> createXyzWriter(const std::string& path, const ScanLayout& layout) {
  return std::make_unique<XyzWriter>(path, layout);
}

namespace {
/// The writer of the format that `named`'s extension names, writing to `path`.
std::unique_ptr<ScanWriter> writerFor(const std::string& named, const std::string& path, const ScanLayout& layout) {
  const std::string e = extensionOf(named);
  if (e == "ply") return createPlyWriter(path, layout);
  if (e == "pcd") return createPcdWriter(path, layout);
  if (e == "xyz" || e == "pts" || e == "txt") return createXyzWriter(path, layout);
  if (e == "las") {
    const double zero[3] = {0, 0, 0};
    return createLasWriter(path, layout, 0, zero, 1e-4);
  }
  if (e.empty())
    throw UsageError(path + ": the file name has no extension, and mscale chooses the output format by it: name the "
                            "file .ply, .pcd, .las or .xyz");
  throw UsageError(named + ": cannot write format '." + e + "': mscale writes .ply, .pcd, .las or .xyz");
}

void writeWhole(const std::string& named, const std::string& path, const PointSet& points,
                const std::vector<std::string>& comments = {}) {
  ScanLayout l;
  l.comments = comments;
  l.points = points.size();
  l.faces = points.faces.size();
  l.normals = points.hasNormals();
  for (const auto& a : points.attributes) l.attributes.emplace_back(a.name, a.type);
  auto w = writerFor(named, path, l);
  w->write(points);
  if (l.faces) w->writeFaces(points.faces);
  w->close();
}
}  // namespace

std::unique_ptr<ScanWriter> createScanWriter(const std::string& path, const ScanLayout& layout) {
  return writerFor(path, path, layout);
}

void writeScan(const std::string& path, const PointSet& points) { writeWhole(path, path, points); }

void writeScanAtomically(const std::string& path, const PointSet& points, const std::vector<std::string>& comments) {
  checkWritable(path);
  const std::string e = extensionOf(path);
  if (e != "ply" && e != "pcd" && e != "xyz" && e != "pts" && e != "txt" && e != "las")
    writerFor(path, path, ScanLayout{});  // throws the UsageError naming the extension, before any file exists
  AtomicFile out(path);
  writeWhole(path, out.tempPath(), points, comments);
  out.commit();
}

void requireExtension(const std::string& option, const std::string& path, const std::string& extension,
                      const std::string& format) {
  std::string tail = path.size() >= extension.size() ? path.substr(path.size() - extension.size()) : "";
  for (auto& c : tail) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (tail != extension)
    throw UsageError(option + " " + path + ": this writes " + format + "; give a name ending in " + extension);
}

void checkWritable(const std::string& path) {
  struct stat st;
  if (!path.empty() && ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw UsageError(path + ": the output is a folder; give a file name");
  if (path.empty() || path.back() == '/') throw UsageError("'" + path + "': the output needs a file name");
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw IoError(path, "cannot write the output: folder '" + dir + "': " + std::strerror(errno));
}

void refuseInputAsOutput(const std::string& option, const std::string& path, const std::vector<std::string>& inputs) {
  struct stat out;
  if (::stat(path.c_str(), &out) != 0) return;  // not there yet: it cannot be an input
  for (const auto& in : inputs) {
    struct stat st;
    if (in.empty() || ::stat(in.c_str(), &st) != 0) continue;
    if (st.st_dev == out.st_dev && st.st_ino == out.st_ino)
      throw UsageError(option + " " + path + " is the same file as the input " + in +
                       ": writing it would destroy the input; give another output name");
  }
}

OutputLock::OutputLock(const std::string& output) : path_(output + ".lock") {
  // Locks and reads back until the locked file is the one under the name: a holder that
  // releases unlinks the file, and a run that opened it just before must not lock a ghost.
  for (int attempt = 0; attempt < 100; ++attempt) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError(path_, std::string("cannot create the lock file: ") + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char buf[32] = {0};
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      ::close(fd_);
      fd_ = -1;
      if (err != EWOULDBLOCK) throw IoError(path_, std::string("cannot lock: ") + std::strerror(err));
      const long pid = n > 0 ? std::strtol(buf, nullptr, 10) : 0;
      throw UsageError(output + ": another mscale run" + (pid > 0 ? " (pid " + std::to_string(pid) + ")" : "") +
                       " is writing this output (lock " + path_ +
                       "); this run stopped before touching anything, nothing was damaged: wait for it or give "
                       "another output name");
    }
    struct stat held, named;
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino)
      break;
    ::close(fd_);
    fd_ = -1;
  }
  if (fd_ < 0) throw IoError(path_, "cannot lock (the lock file keeps changing)");
  const std::string pid = std::to_string(long(::getpid())) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != ssize_t(pid.size())) {
    const int err = errno;
    ::unlink(path_.c_str());
    ::close(fd_);
    fd_ = -1;
    errno = err;
    throw IoError(path_, std::string("cannot write the lock file: ") + std::strerror(errno));
  }
  cleanup_ = registerTempPath(path_, TempKind::Lock);
}

OutputLock::~OutputLock() {
  unregisterTempPath(cleanup_);
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still locked: the next run creates a fresh file
  ::close(fd_);
}

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temp_(path_ + ".part"), cleanup_(registerTempPath(temp_)) {}

AtomicFile::~AtomicFile() {
  if (!committed_) ::unlink(temp_.c_str());
  unregisterTempPath(cleanup_);
}

void AtomicFile::commit() {
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    throw IoError(path_, std::string("cannot rename the finished output into place: ") + std::strerror(errno));
  committed_ = true;
  unregisterTempPath(cleanup_);
  cleanup_ = -1;
}

void writeTextFile(const std::string& path, const std::string& text) {
  AtomicFile atomic(path);
  File f(atomic.tempPath());
  f.put(text);
  f.close();
  atomic.commit();
}

namespace {
void removeFolderOfFiles(const std::string& dir) {
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}
}  // namespace

StagedFolder::StagedFolder(std::string path) : path_(std::move(path)) {
  while (path_.size() > 1 && path_.back() == '/') path_.pop_back();
  temp_ = path_ + ".part";
  removeFolderOfFiles(temp_);
  std::error_code ec;
  if (!std::filesystem::create_directory(temp_, ec))
    throw IoError(path_, "cannot create the folder " + temp_ + " to build the output in: " + ec.message());
  cleanup_ = registerTempPath(temp_, TempKind::Folder);
}

StagedFolder::~StagedFolder() {
  if (!committed_) removeFolderOfFiles(temp_);
  unregisterTempPath(cleanup_);
}

void StagedFolder::commit(const std::function<bool(const std::string& name)>& earlierOutput) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path_, ec)) {
    if (std::rename(temp_.c_str(), path_.c_str()) != 0)
      throw IoError(path_, std::string("cannot rename the finished folder into place: ") + std::strerror(errno));
  } else {
    std::set<std::string> written;
    for (const auto& e : fs::directory_iterator(temp_)) {
      const std::string name = e.path().filename().string(), to = path_ + "/" + name;
      if (std::rename(e.path().c_str(), to.c_str()) != 0)
        throw IoError(to, std::string("cannot rename the finished output into place: ") + std::strerror(errno));
      written.insert(name);
    }
    ::rmdir(temp_.c_str());
    // An earlier run's files that this one did not replace (of a radius fewer) would pass for
    // its own. Listed first, removed after: the listing does not see its own removals.
    std::vector<fs::path> stale;
    if (earlierOutput)
      for (const auto& e : fs::directory_iterator(path_, ec)) {
        const std::string name = e.path().filename().string();
        if (e.is_regular_file(ec) && earlierOutput(name) && !written.count(name)) stale.push_back(e.path());
      }
    for (const auto& p : stale)
      if (!fs::remove(p, ec) && ec) throw IoError(p.string(), "cannot remove this file of an earlier run: " + ec.message());
  }
  committed_ = true;
  unregisterTempPath(cleanup_);
  cleanup_ = -1;
}

}  // namespace mscale::io
