// PLY reader: ascii, binary little and big endian, any scalar types, properties in any order,
// faces from vertex_indices/vertex_index lists and from tristrips; other elements skipped.
#include <algorithm>
#include <cmath>

#include "mscale/core/error.h"
#include "mscale/io/byte_source.h"
#include "mscale/io/format_readers.h"

namespace mscale::io {
namespace {

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::Float32;
  bool isList = false;
  ScalarType countType = ScalarType::UInt8;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> props;
};

enum class PlyFormat { Ascii, BinaryLE, BinaryBE };

bool hostIsLittle() {
  const uint16_t x = 1;
  return *reinterpret_cast<const uint8_t*>(&x) == 1;
}

class PlyReader final : public ScanReader {
 public:
  explicit PlyReader(const std::string& path) : ScanReader(path), src_(path), tokens_(src_) {
    parseHeader();
  }

  size_t readRecords(PointSet& chunk, size_t maxRecords) override {
    if (!vertexReached_) advanceToVertex();
    if (vertexIndex_ < 0 || vertexDone_ >= elements_[size_t(vertexIndex_)].count) return 0;
    const PlyElement& el = elements_[size_t(vertexIndex_)];
    const size_t n = size_t(std::min<uint64_t>(maxRecords, el.count - vertexDone_));
    const size_t base = chunk.size();
    chunk.positions.resize(3 * (base + n));
    if (header_.hasNormals) chunk.normals.resize(3 * (base + n));
    for (auto& a : chunk.attributes) a.values.resize(base + n);
    size_t r = 0;
    if (format_ != PlyFormat::Ascii && !hasLists(el)) r = readBinaryBlocks(el, chunk, base, n);
    std::vector<double> values(el.props.size());
    for (; r < n; ++r) {  // ASCII, lists, or a truncated tail (its error names the record)
      readScalarRecord(el, vertexDone_ + r, values);
      double* p = &chunk.positions[3 * (base + r)];
      for (int k = 0; k < 3; ++k) p[k] = values[size_t(xyz_[k])];
      if (header_.hasNormals)
        for (int k = 0; k < 3; ++k) chunk.normals[3 * (base + r) + size_t(k)] = float(values[size_t(nxyz_[k])]);
      for (size_t a = 0; a < attrProps_.size(); ++a) chunk.attributes[a].values[base + r] = values[attrProps_[a]];
    }
    vertexDone_ += n;
    recordIndex_ += n;
    return n;
  }

  /// Fixed-size binary vertex records, decoded straight from the source's buffer in blocks of
  /// about 1 MB, each field from its own offset: the same values as readScalarRecord, without
  /// a per-record call and without the properties nothing reads. Returns the records decoded;
  /// fewer than n when the file ends inside the block (the caller's per-record reads then say
  /// which record is truncated).
  size_t readBinaryBlocks(const PlyElement& el, PointSet& chunk, size_t base, size_t n) {
    const size_t rec = recordSize(el);
    std::vector<size_t> offset(el.props.size());
    for (size_t i = 1; i < el.props.size(); ++i) offset[i] = offset[i - 1] + scalarSize(el.props[i - 1].type);
    struct Field {
      size_t offset;
      ScalarType type;
    };
    auto field = [&](int prop) { return Field{offset[size_t(prop)], el.props[size_t(prop)].type}; };
    const Field xyz[3] = {field(xyz_[0]), field(xyz_[1]), field(xyz_[2])};
    Field nxyz[3] = {};
    if (header_.hasNormals)
      for (int k = 0; k < 3; ++k) nxyz[k] = field(nxyz_[k]);
    const size_t perBlock = std::max<size_t>(1, (size_t(1) << 20) / std::max<size_t>(1, rec));
    size_t r = 0;
    while (r < n) {
      const size_t m = std::min(perBlock, n - r);
      const unsigned char* p = src_.peek(m * rec);
      if (!p) break;
      for (size_t i = 0; i < m; ++i, p += rec) {
        double* q = &chunk.positions[3 * (base + r + i)];
        for (int k = 0; k < 3; ++k) q[k] = loadScalar(p + xyz[k].offset, xyz[k].type, swap_);
        if (header_.hasNormals)
          for (int k = 0; k < 3; ++k)
            chunk.normals[3 * (base + r + i) + size_t(k)] = float(loadScalar(p + nxyz[k].offset, nxyz[k].type, swap_));
        for (size_t a = 0; a < attrProps_.size(); ++a)
          chunk.attributes[a].values[base + r + i] =
              loadScalar(p + offset[attrProps_[a]], el.props[attrProps_[a]].type, swap_);
      }
      src_.skip(m * rec);
      r += m;
    }
    return r;
  }

  /// Binary bodies whose vertex records, and the elements before them, have a fixed size.
  bool seekRecord(uint64_t record) override {
    if (format_ == PlyFormat::Ascii) return false;
    uint64_t offset = bodyStart_;
    for (size_t e = 0; e <= size_t(vertexIndex_); ++e) {
      if (hasLists(elements_[e])) return false;
      if (e < size_t(vertexIndex_)) offset += recordSize(elements_[e]) * elements_[e].count;
    }
    src_.seek(offset + record * recordSize(elements_[size_t(vertexIndex_)]));
    vertexReached_ = true;
    vertexDone_ = recordIndex_ = record;
    return true;
  }

  std::vector<Triangle> readFaces() override {
    if (!vertexReached_) advanceToVertex();
    // Skip vertex records the caller did not read.
    if (vertexIndex_ >= 0) {
      std::vector<double> values;
      const PlyElement& el = elements_[size_t(vertexIndex_)];
      values.resize(el.props.size());
      for (; vertexDone_ < el.count; ++vertexDone_) readScalarRecord(el, vertexDone_, values);
    }
    for (size_t e = size_t(vertexIndex_ + 1); e < elements_.size(); ++e) consumeElement(e);
    checkNothingAfterBody();
    const uint64_t nv = vertexIndex_ >= 0 ? elements_[size_t(vertexIndex_)].count : 0;
    validateFaces(path_, faces_, nv);
    return std::move(faces_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_, what); }

  void parseHeader() {
    std::string line;
    if (!src_.readLine(line) || line != "ply") fail("not a PLY file (first line must be 'ply')");
    bool sawFormat = false, sawEnd = false;
    uint64_t lineNo = 1;
    while (src_.readLine(line)) {
      ++lineNo;
      std::vector<std::string> w;
      {
        size_t i = 0;
        while (i < line.size()) {
          while (i < line.size() && std::isspace((unsigned char)line[i])) ++i;
          size_t b = i;
          while (i < line.size() && !std::isspace((unsigned char)line[i])) ++i;
          if (i > b) w.push_back(line.substr(b, i - b));
        }
      }
      if (w.empty()) continue;
      const std::string where = "header line " + std::to_string(lineNo) + ": ";
      if (w[0] == "comment" || w[0] == "obj_info") {
        const size_t at = line.find(w[0]) + w[0].size();
        const std::string text = at < line.size() ? line.substr(line.find_first_not_of(" \t", at) == std::string::npos ? line.size() : line.find_first_not_of(" \t", at)) : "";
        header_.comments.push_back(w[0] == "obj_info" ? "obj_info " + text : text);
      } else if (w[0] == "format") {
        if (w.size() < 2) fail(where + "format line without a format");
        if (w[1] == "ascii") format_ = PlyFormat::Ascii;
        else if (w[1] == "binary_little_endian") format_ = PlyFormat::BinaryLE;
        else if (w[1] == "binary_big_endian") format_ = PlyFormat::BinaryBE;
        else fail(where + "unknown PLY format '" + w[1] + "'");
        // 1.0 is the only PLY version there is: another number is a format this reader does not know.
        double version;
        if (w.size() < 3) fail(where + "format line without a version (expected 'format " + w[1] + " 1.0')");
        if (!parseDouble(w[2], version) || version != 1.0)
          fail(where + "unknown PLY version '" + w[2] + "' (this reader knows 1.0)");
        header_.variant = w[1];
        sawFormat = true;
      } else if (w[0] == "element") {
        if (w.size() != 3) fail(where + "expected 'element NAME COUNT'");
        int64_t c;
        if (!parseInt64(w[2], c)) fail(where + "element count '" + w[2] + "' is not an integer");
        if (c < 0) fail(where + "negative element count " + w[2]);
        // Each element is declared once: a second 'vertex' would mix the columns of two
        // record layouts (fuzz_scan_readers: it read past the record's values).
        for (const auto& other : elements_)
          if (other.name == w[1]) fail(where + "element '" + w[1] + "' declared twice");
        PlyElement el;
        el.name = w[1];
        el.count = uint64_t(c);
        elements_.push_back(el);
      } else if (w[0] == "property") {
        if (elements_.empty()) fail(where + "property before any element");
        PlyProperty p;
        if (w.size() == 5 && w[1] == "list") {
          p.isList = true;
          if (!parsePlyType(w[2], p.countType) || !parsePlyType(w[3], p.type))
            fail(where + "unknown list property type '" + w[2] + " " + w[3] + "'");
          if (p.countType == ScalarType::Float32 || p.countType == ScalarType::Float64)
            fail(where + "list count type must be an integer type");
          p.name = w[4];
          // Vertex indices must be declared as integers: a float list would be read as its values
          // truncated (0.5 as vertex 0), a wrong header passing for a mesh. Refused even when every
          // value happens to be integral, since the header itself is wrong.
          const std::string& el = elements_.back().name;
          if ((el == "face" || el == "tristrips") && isIndexList(p) &&
              (p.type == ScalarType::Float32 || p.type == ScalarType::Float64))
            fail(where + el + " property '" + p.name + "' is a list of " + plyTypeName(p.type) +
                 ": vertex indices need an integer type (e.g. 'property list uchar int " + p.name + "')");
        } else if (w.size() == 3) {
          if (!parsePlyType(w[1], p.type)) fail(where + "unknown property type '" + w[1] + "'");
          p.name = w[2];
        } else {
          fail(where + "malformed property line '" + line + "'");
        }
        for (const auto& other : elements_.back().props)
          if (other.name == p.name)
            fail(where + "property '" + p.name + "' of element '" + elements_.back().name + "' declared twice");
        elements_.back().props.push_back(p);
      } else if (w[0] == "end_header") {
        sawEnd = true;
        break;
      } else {
        fail(where + "unknown header keyword '" + w[0] + "'");
      }
    }
    tokens_.setLine(lineNo);
    if (!sawFormat) fail("PLY header has no format line");
    if (!sawEnd) fail("PLY header has no end_header (truncated or not PLY)");
    swap_ = (format_ == PlyFormat::BinaryLE) != hostIsLittle();
    header_.format = "ply";

    for (size_t e = 0; e < elements_.size(); ++e) {
      const PlyElement& el = elements_[e];
      if (el.name == "vertex") {
        vertexIndex_ = int(e);
        for (size_t i = 0; i < el.props.size(); ++i) {
          const auto& p = el.props[i];
          const int axis = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
          const int naxis = p.name == "nx" ? 0 : p.name == "ny" ? 1 : p.name == "nz" ? 2 : -1;
          if (p.isList) continue;
          if (axis >= 0) xyz_[axis] = int(i);
          else if (naxis >= 0) nxyz_[naxis] = int(i);
          else {
            attrProps_.push_back(i);
            header_.attributes.emplace_back(p.name, p.type);
          }
        }
        for (int k = 0; k < 3; ++k)
          if (xyz_[k] < 0) fail(std::string("vertex element has no '") + "xyz"[k] + "' property");
        header_.records = el.count;
        header_.hasNormals = nxyz_[0] >= 0 && nxyz_[1] >= 0 && nxyz_[2] >= 0;
        if (!header_.hasNormals)
          for (int k = 0; k < 3; ++k)
            if (nxyz_[k] >= 0) {  // a lone nx: keep it as an attribute rather than lose it
              attrProps_.push_back(size_t(nxyz_[k]));
              header_.attributes.emplace_back(el.props[size_t(nxyz_[k])].name, el.props[size_t(nxyz_[k])].type);
            }
      } else if (el.name == "face" || el.name == "tristrips") {
        header_.faceRecords += el.count;
      }
    }
    if (vertexIndex_ < 0) fail("PLY file has no vertex element");
    bodyStart_ = src_.offset();
    // A body smaller than its fixed-size records is truncated: say so before reading.
    if (format_ != PlyFormat::Ascii) {
      uint64_t minBytes = 0;
      for (const auto& el : elements_) {
        uint64_t rec = 0;
        for (const auto& p : el.props) rec += scalarSize(p.isList ? p.countType : p.type);
        minBytes += rec * el.count;
      }
      if (src_.fileSize() - src_.offset() < minBytes)
        fail("truncated: the header announces at least " + std::to_string(minBytes) + " body bytes, the file has " +
             std::to_string(src_.fileSize() - src_.offset()));
    }
  }

  double readBinaryScalar(ScalarType t, const std::string& what) {
    const size_t n = scalarSize(t);
    const unsigned char* p = src_.peek(n);
    if (!p) fail("truncated in " + what);
    double v = loadScalar(p, t, swap_);
    src_.skip(n);
    return v;
  }

  double readAsciiScalar(ScalarType t, const std::string& what) {
    std::string_view tok;
    if (!tokens_.next(tok)) fail("truncated in " + what + misplaced_);
    double v;
    if (!parseDouble(tok, v))
      fail(what + " (line " + std::to_string(tokens_.line()) + "): '" + std::string(tok) +
           "' is not a number");
    if (t == ScalarType::Float32 || t == ScalarType::Float64) return v;
    const std::string at = what + ": '" + std::string(tok) + "'", line = "line " + std::to_string(tokens_.line());
    if (v != std::floor(v)) fail(at + " is not an integer for a " + plyTypeName(t) + " property (" + line + ")");
    // A value the declared type cannot hold would be stored wrapped or clamped in a binary
    // copy of the file, and a count or index of that type would lie: refused, as binary cannot.
    const auto [lo, hi] = integerRange(t);
    if (v < lo || v > hi)
      fail(at + " is out of the range of PLY type " + plyTypeName(t) + " (" + formatInteger(lo) + " to " +
           formatInteger(hi) + "; " + line + ")");
    return v;
  }

  static std::pair<double, double> integerRange(ScalarType t) {
    switch (t) {
      case ScalarType::Int8: return {-128.0, 127.0};
      case ScalarType::UInt8: return {0.0, 255.0};
      case ScalarType::Int16: return {-32768.0, 32767.0};
      case ScalarType::UInt16: return {0.0, 65535.0};
      case ScalarType::Int32: return {-2147483648.0, 2147483647.0};
      case ScalarType::UInt32: return {0.0, 4294967295.0};
      case ScalarType::Int64: return {-9223372036854775808.0, 9223372036854775807.0};
      case ScalarType::UInt64: return {0.0, 18446744073709551615.0};
      default: return {-INFINITY, INFINITY};
    }
  }
  static std::string formatInteger(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.0f", v);
    return b;
  }

  double readScalar(ScalarType t, const std::string& what) {
    return format_ == PlyFormat::Ascii ? readAsciiScalar(t, what) : readBinaryScalar(t, what);
  }

  std::string recordName(const PlyElement& el, uint64_t r) const { return el.name + " " + std::to_string(r); }

  /// Reads one record of scalar (and skipped list) properties into values[prop].
  void readScalarRecord(const PlyElement& el, uint64_t r, std::vector<double>& values) {
    if (format_ == PlyFormat::BinaryLE || format_ == PlyFormat::BinaryBE) {
      if (!hasLists(el)) {  // fast path: the whole record at once
        const size_t rec = recordSize(el);
        const unsigned char* p = src_.peek(rec);
        if (!p) fail("truncated in " + recordName(el, r) + " of " + std::to_string(el.count));
        size_t off = 0;
        for (size_t i = 0; i < el.props.size(); ++i) {
          values[i] = loadScalar(p + off, el.props[i].type, swap_);
          off += scalarSize(el.props[i].type);
        }
        src_.skip(rec);
        return;
      }
    }
    uint64_t first = 0;  // ASCII: the line of the record's first token
    for (size_t i = 0; i < el.props.size(); ++i) {
      const auto& p = el.props[i];
      if (p.isList) {
        const double c = readScalar(p.countType, recordName(el, r));
        if (i == 0) first = tokens_.line();
        checkListLength(c, p, el, r);
        for (uint64_t j = 0; j < uint64_t(c); ++j) readScalar(p.type, recordName(el, r));
        values[i] = 0;
      } else {
        values[i] = readScalar(p.type, recordName(el, r));
        if (i == 0) first = tokens_.line();
      }
    }
    if (format_ == PlyFormat::Ascii) noteRecordLines(el, r, first);
  }

  /// ASCII values are read as a stream of tokens, lines or not, as other readers do; so a value
  /// missing or extra shows only where the counts run out, far from it. The first record that
  /// is not alone on its own line is where it went wrong: the messages of a truncated body and
  /// of text after it name it.
  void noteRecordLines(const PlyElement& el, uint64_t r, uint64_t first) {
    const uint64_t last = tokens_.line();
    if (misplaced_.empty() && (first != last || first == lastRecordLine_))
      misplaced_ = "; line " + std::to_string(first) + " is the first that does not hold exactly one " + el.name +
                   " record: a value missing or extra there?";
    lastRecordLine_ = last;
  }

  /// A list cannot be longer than the bytes left in the file: catches lying counts early.
  void checkListLength(double c, const PlyProperty& p, const PlyElement& el, uint64_t r) const {
    // ASCII lists grow only with tokens actually read, so only binary ones need the bound.
    const uint64_t left = src_.fileSize() - src_.offset();
    const double per = format_ == PlyFormat::Ascii ? 0.0 : double(scalarSize(p.type));
    if (c < 0 || c * per > double(left))
      fail(recordName(el, r) + ": list length " + std::to_string(int64_t(c)) + " exceeds what is left of the file");
  }

  static bool isIndexList(const PlyProperty& p) { return p.name == "vertex_indices" || p.name == "vertex_index"; }
  static bool hasLists(const PlyElement& el) {
    return std::any_of(el.props.begin(), el.props.end(), [](const PlyProperty& p) { return p.isList; });
  }
  static size_t recordSize(const PlyElement& el) {
    size_t s = 0;
    for (const auto& p : el.props) s += scalarSize(p.type);
    return s;
  }

  void advanceToVertex() {
    for (size_t e = 0; e < size_t(vertexIndex_); ++e) consumeElement(e);
    vertexReached_ = true;
  }

  /// Reads a non-vertex element: faces and strips are kept, anything else is skipped.
  void consumeElement(size_t e) {
    const PlyElement& el = elements_[e];
    const bool isFace = el.name == "face", isStrip = el.name == "tristrips";
    int listProp = -1;
    if (isFace || isStrip)
      for (size_t i = 0; i < el.props.size(); ++i)
        if (el.props[i].isList && isIndexList(el.props[i])) listProp = int(i);
    if ((isFace || isStrip) && listProp < 0) fail(el.name + " element has no vertex_indices list");
    if (!hasLists(el) && format_ != PlyFormat::Ascii) {
      if (!src_.skipBytes(recordSize(el) * el.count)) fail("truncated in element '" + el.name + "'");
      return;
    }
    std::vector<int64_t> idx;
    for (uint64_t r = 0; r < el.count; ++r) {
      for (size_t i = 0; i < el.props.size(); ++i) {
        const auto& p = el.props[i];
        if (!p.isList) {
          readScalar(p.type, recordName(el, r));
          continue;
        }
        const double c = readScalar(p.countType, recordName(el, r));
        checkListLength(c, p, el, r);
        const uint64_t n = uint64_t(c);
        const bool keep = int(i) == listProp;
        idx.clear();
        for (uint64_t j = 0; j < n; ++j) {
          const double v = readScalar(p.type, recordName(el, r));
          // A value beyond int64 (a uint64 or an ASCII 1e30) is kept as "huge" rather than
          // converted, which is undefined; checkIndex then names it.
          if (keep) idx.push_back(std::fabs(v) < 9.0e18 ? int64_t(v) : INT64_MAX);
        }
        if (!keep) continue;
        if (isFace) addPolygon(idx, el, r);
        else addStrips(idx, el, r);
      }
    }
  }

  /// The body must end where the header says it does. Records after the last element mean a
  /// count that is too small (a writer that lied, a file cut and re-joined) or appended data;
  /// reading on silently would drop them. ASCII: only whitespace may follow. Binary: nothing, or
  /// one line ending ("\n" or "\r\n"), which some writers put after the body as after the header;
  /// anything else, even a byte, is refused with the count, since a record can be a single byte.
  void checkNothingAfterBody() {
    if (format_ == PlyFormat::Ascii) {
      std::string_view tok;
      if (tokens_.next(tok))
        fail("text after the last element at line " + std::to_string(tokens_.line()) + " ('" +
             std::string(tok.substr(0, 20)) + "'; the header announces " + announcedCounts() + ")" + misplaced_);
      return;
    }
    const uint64_t extra = src_.bytesPastBody();
    if (extra > 0)
      fail(std::to_string(extra) + " bytes after the last element (the header announces " + announcedCounts() +
           "): a count is wrong or data was appended");
  }

  /// "35947 vertex and 69451 face records", for messages.
  std::string announcedCounts() const {
    std::string s;
    for (size_t e = 0; e < elements_.size(); ++e) {
      if (e > 0) s += e + 1 == elements_.size() ? " and " : ", ";
      s += std::to_string(elements_[e].count) + " " + elements_[e].name;
    }
    return s + " records";
  }

  void checkIndex(int64_t v, const PlyElement& el, uint64_t r) const {
    if (v < 0 || v > int64_t(UINT32_MAX)) fail(recordName(el, r) + ": negative or huge vertex index " + std::to_string(v));
  }

  void addPolygon(const std::vector<int64_t>& idx, const PlyElement& el, uint64_t r) {
    if (idx.size() < 3) fail(recordName(el, r) + ": a face needs at least 3 vertices, has " + std::to_string(idx.size()));
    for (int64_t v : idx) checkIndex(v, el, r);
    for (size_t k = 1; k + 1 < idx.size(); ++k)  // fan triangulation
      faces_.push_back({uint32_t(idx[0]), uint32_t(idx[k]), uint32_t(idx[k + 1])});
  }

  /// Triangle strips: -1 restarts a strip; every other triangle flips to keep the orientation.
  void addStrips(const std::vector<int64_t>& idx, const PlyElement& el, uint64_t r) {
    size_t start = 0;
    for (size_t k = 0; k <= idx.size(); ++k) {
      if (k < idx.size() && idx[k] != -1) continue;
      for (size_t j = start; j + 2 < k; ++j) {
        const int64_t a = idx[j], b = idx[j + 1], c = idx[j + 2];
        checkIndex(a, el, r), checkIndex(b, el, r), checkIndex(c, el, r);
        if (a == b || b == c || a == c) continue;  // degenerate joins between strips
        if ((j - start) % 2 == 0) faces_.push_back({uint32_t(a), uint32_t(b), uint32_t(c)});
        else faces_.push_back({uint32_t(b), uint32_t(a), uint32_t(c)});
      }
      start = k + 1;
    }
  }

  ByteSource src_;
  TokenReader tokens_;
  PlyFormat format_ = PlyFormat::Ascii;
  bool swap_ = false;
  std::vector<PlyElement> elements_;
  int vertexIndex_ = -1;
  uint64_t lastRecordLine_ = 0;  // ASCII: the line the last record ended on
  std::string misplaced_;        // ASCII: the first record not alone on its line, for messages
  int xyz_[3] = {-1, -1, -1}, nxyz_[3] = {-1, -1, -1};
  std::vector<size_t> attrProps_;
  bool vertexReached_ = false;
  uint64_t bodyStart_ = 0;  // the first byte after end_header
  uint64_t vertexDone_ = 0;
  std::vector<Triangle> faces_;
};

}  // namespace

std::unique_ptr<ScanReader> openPly(const std::string& path) { return std::make_unique<PlyReader>(path); }

}  // namespace mscale::io
