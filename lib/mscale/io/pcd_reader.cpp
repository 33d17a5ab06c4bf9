// PCD reader (PCL 0.7 and 0.6): ascii, binary and binary_compressed bodies; organized clouds;
// VIEWPOINT; packed rgb/rgba split into red, green, blue attributes.
#include <cmath>
#include <cstring>
#include <sstream>

#include "mscale/core/error.h"
#include "mscale/io/byte_source.h"
#include "mscale/io/format_readers.h"
#include "mscale/io/lzf.h"

namespace mscale::io {
namespace {

struct PcdField {
  std::string name;
  ScalarType type = ScalarType::Float32;
  size_t size = 4;
  size_t count = 1;
  size_t offset = 0;  // byte offset inside a binary record
};

/// Where a value of the record goes.
enum class Target { X, Y, Z, NX, NY, NZ, Rgb, Attribute, Skip };

class PcdReader final : public ScanReader {
 public:
  explicit PcdReader(const std::string& path) : ScanReader(path), src_(path), tokens_(src_) {
    parseHeader();
    if (header_.records == 0) checkNothingAfterBody();  // readRecords never reaches its check then
  }

  size_t readRecords(PointSet& chunk, size_t maxRecords) override {
    if (done_ >= header_.records) return 0;
    const size_t n = size_t(std::min<uint64_t>(maxRecords, header_.records - done_));
    const size_t base = chunk.size();
    chunk.positions.resize(3 * (base + n));
    if (header_.hasNormals) chunk.normals.resize(3 * (base + n));
    for (auto& a : chunk.attributes) a.values.resize(base + n);
    for (size_t r = 0; r < n; ++r) {
      const uint64_t rec = done_ + r;
      if (data_ == "ascii") readAscii(rec);
      else if (data_ == "binary") readBinary(rec);
      else readCompressed(rec);
      store(chunk, base + r);
    }
    done_ += n;
    if (done_ == header_.records) checkNothingAfterBody();  // POINTS 0: checked when the header is read
    recordIndex_ += n;
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_, what); }

  static bool typeOf(char t, size_t size, ScalarType& out) {
    if (t == 'F' && size == 4) out = ScalarType::Float32;
    else if (t == 'F' && size == 8) out = ScalarType::Float64;
    else if (t == 'I' && size == 1) out = ScalarType::Int8;
    else if (t == 'I' && size == 2) out = ScalarType::Int16;
    else if (t == 'I' && size == 4) out = ScalarType::Int32;
    else if (t == 'I' && size == 8) out = ScalarType::Int64;
    else if (t == 'U' && size == 1) out = ScalarType::UInt8;
    else if (t == 'U' && size == 2) out = ScalarType::UInt16;
    else if (t == 'U' && size == 4) out = ScalarType::UInt32;
    else if (t == 'U' && size == 8) out = ScalarType::UInt64;
    else return false;
    return true;
  }

  void parseHeader() {
    std::string line;
    std::vector<std::string> names, sizes, types, counts;
    bool sawData = false;
    uint64_t lineNo = 0, points = 0;
    bool sawPoints = false, sawWidth = false;
    std::vector<double> vp;
    while (src_.readLine(line)) {
      ++lineNo;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ss(line);
      std::string key;
      ss >> key;
      std::vector<std::string> w;
      for (std::string t; ss >> t;) w.push_back(t);
      const std::string where = "header line " + std::to_string(lineNo) + ": ";
      auto toUInt = [&](const std::string& s) {
        int64_t v;
        if (!parseInt64(s, v)) fail(where + "'" + s + "' is not an integer");
        if (v < 0) fail(where + "negative value " + s);
        return uint64_t(v);
      };
      if (key == "VERSION") continue;
      else if (key == "FIELDS" || key == "COLUMNS") names = w;
      else if (key == "SIZE") sizes = w;
      else if (key == "TYPE") types = w;
      else if (key == "COUNT") counts = w;
      else if (key == "WIDTH") { header_.width = uint32_t(toUInt(w.empty() ? "" : w[0])); sawWidth = true; }
      else if (key == "HEIGHT") header_.height = uint32_t(toUInt(w.empty() ? "" : w[0]));
      else if (key == "POINTS") { points = toUInt(w.empty() ? "" : w[0]); sawPoints = true; }
      else if (key == "VIEWPOINT") {
        for (const auto& t : w) {
          double v;
          if (!parseDouble(t, v)) fail(where + "VIEWPOINT value '" + t + "' is not a number");
          vp.push_back(v);
        }
        if (vp.size() != 7) fail(where + "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
      } else if (key == "DATA") {
        if (w.empty()) fail(where + "DATA without a kind");
        data_ = w[0];
        if (data_ != "ascii" && data_ != "binary" && data_ != "binary_compressed")
          fail(where + "unknown DATA kind '" + data_ + "'");
        sawData = true;
        break;
      } else {
        fail(where + "unknown header keyword '" + key + "' (not a PCD file?)");
      }
    }
    if (!sawData) fail("not a PCD file or truncated header (no DATA line)");
    if (names.empty()) fail("PCD header has no FIELDS");
    if (sizes.size() != names.size() || types.size() != names.size())
      fail("PCD header: FIELDS, SIZE and TYPE have different lengths");
    if (!counts.empty() && counts.size() != names.size()) fail("PCD header: COUNT has a different length than FIELDS");
    if (!sawWidth) fail("PCD header has no WIDTH");
    if (header_.height == 0) header_.height = 1;
    if (!sawPoints) points = uint64_t(header_.width) * header_.height;
    if (points != uint64_t(header_.width) * header_.height)
      fail("PCD header: POINTS " + std::to_string(points) + " is not WIDTH x HEIGHT");
    header_.records = points;
    header_.format = "pcd";
    header_.variant = data_ + (header_.height > 1 ? " organized " + std::to_string(header_.width) + "x" +
                                                        std::to_string(header_.height)
                                                  : std::string());
    size_t offset = 0;
    for (size_t i = 0; i < names.size(); ++i) {
      PcdField f;
      f.name = names[i];
      int64_t sz, ct = 1;
      if (!parseInt64(sizes[i], sz) || sz <= 0) fail("PCD header: bad SIZE '" + sizes[i] + "'");
      if (!counts.empty() && (!parseInt64(counts[i], ct) || ct <= 0)) fail("PCD header: bad COUNT '" + counts[i] + "'");
      f.size = size_t(sz);
      f.count = size_t(ct);
      if (types[i].size() != 1 || !typeOf(types[i][0], f.size, f.type))
        fail("PCD header: unsupported TYPE/SIZE '" + types[i] + "'/" + sizes[i] + " for field '" + f.name + "'");
      f.offset = offset;
      offset += f.size * f.count;
      fields_.push_back(f);
    }
    recordSize_ = offset;
    // Map every value (field, component) to its target.
    int seen[6] = {0, 0, 0, 0, 0, 0};
    for (const auto& f : fields_) {
      for (size_t c = 0; c < f.count; ++c) {
        Target t = Target::Skip;
        const std::string& n = f.name;
        if (f.count == 1) {
          if (n == "x") t = Target::X;
          else if (n == "y") t = Target::Y;
          else if (n == "z") t = Target::Z;
          else if (n == "normal_x") t = Target::NX;
          else if (n == "normal_y") t = Target::NY;
          else if (n == "normal_z") t = Target::NZ;
          else if ((n == "rgb" || n == "rgba") && f.size == 4) t = Target::Rgb;
          else if (n == "_") t = Target::Skip;
          else t = Target::Attribute;
        } else if (n != "_") {
          t = Target::Attribute;
        }
        if (int(t) <= int(Target::NZ)) ++seen[int(t)];
        if (t == Target::Attribute) {
          attrSlot_.push_back(header_.attributes.size());
          header_.attributes.emplace_back(f.count == 1 ? n : n + "_" + std::to_string(c), f.type);
        } else if (t == Target::Rgb) {
          attrSlot_.push_back(header_.attributes.size());
          header_.attributes.emplace_back("red", ScalarType::UInt8);
          header_.attributes.emplace_back("green", ScalarType::UInt8);
          header_.attributes.emplace_back("blue", ScalarType::UInt8);
        } else {
          attrSlot_.push_back(0);
        }
        targets_.push_back(t);
      }
    }
    if (!seen[0] || !seen[1] || !seen[2]) fail("PCD file has no x, y and z fields");
    header_.hasNormals = seen[3] && seen[4] && seen[5];
    if (!header_.hasNormals)
      for (size_t v = 0; v < targets_.size(); ++v)
        if (targets_[v] == Target::NX || targets_[v] == Target::NY || targets_[v] == Target::NZ) targets_[v] = Target::Skip;
    if (vp.size() == 7) {
      const bool identity = vp[0] == 0 && vp[1] == 0 && vp[2] == 0 && vp[3] == 1 && vp[4] == 0 && vp[5] == 0 && vp[6] == 0;
      // The default VIEWPOINT is only a real sensor origin for organized (range-image) clouds.
      if (!identity || header_.height > 1) header_.viewpoint = std::array<double, 3>{vp[0], vp[1], vp[2]};
      header_.comments.push_back("VIEWPOINT " + std::to_string(vp[0]) + " " + std::to_string(vp[1]) + " " +
                                 std::to_string(vp[2]) + " " + std::to_string(vp[3]) + " " + std::to_string(vp[4]) +
                                 " " + std::to_string(vp[5]) + " " + std::to_string(vp[6]));
    }
    values_.resize(targets_.size());
    raw_.resize(targets_.size());
    tokens_.setLine(lineNo);
    if (data_ == "binary" && src_.fileSize() - src_.offset() < recordSize_ * header_.records)
      fail("truncated: " + std::to_string(header_.records) + " records of " + std::to_string(recordSize_) +
           " bytes announced, the body has " + std::to_string(src_.fileSize() - src_.offset()) + " bytes");
    if (data_ == "binary_compressed") loadCompressed();
    bodyStart_ = src_.offset();
  }

  bool seekRecord(uint64_t record) override {
    if (data_ != "binary") return false;
    src_.seek(bodyStart_ + record * recordSize_);
    done_ = recordIndex_ = record;
    return true;
  }

  /// The rule of the PLY reader: the body ends where the header says. ASCII: only whitespace
  /// may follow the last point; binary: nothing, or one line ending. More means a count that
  /// is too small (POINTS, WIDTH x HEIGHT) or appended data, which reading on would drop.
  /// binary_compressed is exempt: its block gives its own size, and PCL sizes the file with
  /// slack after it (3.9 kB in both PCL files of the sample data).
  void checkNothingAfterBody() {
    if (data_ == "binary_compressed") return;
    if (data_ == "ascii") {
      std::string_view tok;
      if (tokens_.next(tok))
        fail("text after the last point at line " + std::to_string(tokens_.line()) + " ('" +
             std::string(tok.substr(0, 20)) + "'; the header announces POINTS " + std::to_string(header_.records) + ")");
      return;
    }
    const uint64_t extra = src_.bytesPastBody();
    if (extra > 0)
      fail(std::to_string(extra) + " bytes after the last point (the header announces POINTS " +
           std::to_string(header_.records) + "): a count is wrong or data was appended");
  }

  void loadCompressed() {
    uint32_t sizes[2];
    if (!src_.read(sizes, 8)) fail("truncated binary_compressed body (no size words)");
    const uint64_t expect = recordSize_ * header_.records;
    if (sizes[1] != expect)
      fail("binary_compressed: uncompressed size " + std::to_string(sizes[1]) + " does not match " +
           std::to_string(header_.records) + " records of " + std::to_string(recordSize_) + " bytes");
    if (sizes[0] > src_.fileSize() - src_.offset())
      fail("truncated binary_compressed body: " + std::to_string(sizes[0]) + " compressed bytes announced, " +
           std::to_string(src_.fileSize() - src_.offset()) + " present");
    std::vector<unsigned char> packed(sizes[0]);
    if (!src_.read(packed.data(), packed.size())) fail("truncated binary_compressed body");
    unpacked_.resize(expect);
    if (!lzfDecompress(packed.data(), packed.size(), unpacked_.data(), unpacked_.size()))
      fail("binary_compressed body is corrupt (LZF decompression failed)");
  }

  void readAscii(uint64_t rec) {
    for (size_t v = 0; v < targets_.size(); ++v) {
      std::string_view tok;
      if (!tokens_.next(tok)) fail("truncated: point " + std::to_string(rec) + " of " + std::to_string(header_.records));
      double d;
      if (tok == "nan" || tok == "NaN" || tok == "-nan") d = std::nan("");
      else if (!parseDouble(tok, d))
        fail("line " + std::to_string(tokens_.line()) + ": '" + std::string(tok) + "' is not a number");
      values_[v] = d;
      uint32_t bits = 0;
      if (targets_[v] == Target::Rgb) {  // ascii rgb is the packed float or its integer value
        if (tok.find_first_of(".eE") == std::string_view::npos && d >= 0 && d <= 4294967295.0) bits = uint32_t(d);
        else { float f = float(d); std::memcpy(&bits, &f, 4); }
      }
      raw_[v] = bits;
    }
  }

  void decodeValue(size_t v, const unsigned char* p, ScalarType t) {
    values_[v] = loadScalar(p, t, false);
    if (targets_[v] == Target::Rgb) std::memcpy(&raw_[v], p, 4);
  }

  void readBinary(uint64_t rec) {
    const unsigned char* p = src_.peek(recordSize_);
    if (!p) fail("truncated: point " + std::to_string(rec) + " of " + std::to_string(header_.records));
    size_t v = 0;
    for (const auto& f : fields_)
      for (size_t c = 0; c < f.count; ++c, ++v) decodeValue(v, p + f.offset + c * f.size, f.type);
    src_.skip(recordSize_);
  }

  /// binary_compressed stores the fields one after the other (structure of arrays).
  void readCompressed(uint64_t rec) {
    size_t v = 0, fieldStart = 0;
    for (const auto& f : fields_) {
      const size_t stride = f.size * f.count;
      for (size_t c = 0; c < f.count; ++c, ++v)
        decodeValue(v, unpacked_.data() + fieldStart + rec * stride + c * f.size, f.type);
      fieldStart += stride * header_.records;
    }
  }

  void store(PointSet& chunk, size_t i) {
    for (size_t v = 0; v < targets_.size(); ++v) {
      const double d = values_[v];
      switch (targets_[v]) {
        case Target::X: chunk.positions[3 * i] = d; break;
        case Target::Y: chunk.positions[3 * i + 1] = d; break;
        case Target::Z: chunk.positions[3 * i + 2] = d; break;
        case Target::NX: chunk.normals[3 * i] = float(d); break;
        case Target::NY: chunk.normals[3 * i + 1] = float(d); break;
        case Target::NZ: chunk.normals[3 * i + 2] = float(d); break;
        case Target::Rgb: {
          const uint32_t bits = raw_[v];
          chunk.attributes[attrSlot_[v]].values[i] = (bits >> 16) & 0xff;
          chunk.attributes[attrSlot_[v] + 1].values[i] = (bits >> 8) & 0xff;
          chunk.attributes[attrSlot_[v] + 2].values[i] = bits & 0xff;
          break;
        }
        case Target::Attribute: chunk.attributes[attrSlot_[v]].values[i] = d; break;
        case Target::Skip: break;
      }
    }
  }

  ByteSource src_;
  TokenReader tokens_;
  std::string data_;
  std::vector<PcdField> fields_;
  std::vector<Target> targets_;
  std::vector<size_t> attrSlot_;
  std::vector<double> values_;
  std::vector<uint32_t> raw_;
  size_t recordSize_ = 0;
  uint64_t done_ = 0;
  uint64_t bodyStart_ = 0;  // the first record of a binary body
  std::vector<unsigned char> unpacked_;
};

}  // namespace

std::unique_ptr<ScanReader> openPcd(const std::string& path) { return std::make_unique<PcdReader>(path); }

}  // namespace mscale::io
