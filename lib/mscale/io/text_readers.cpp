// Text formats: XYZ/PTS (x y z [nx ny nz] [more columns]), OBJ (v, vn, f in all four forms,
// negative indices) and OFF (OFF/COFF/NOFF/CNOFF, comments). OBJ and OFF are mesh formats of
// moderate size and are parsed whole at open; XYZ streams.
#include <algorithm>
#include <cmath>

#include "mscale/core/error.h"
#include "mscale/io/byte_source.h"
#include "mscale/io/format_readers.h"

namespace mscale::io {
namespace {

bool isComment(const std::string& line) {
  size_t i = line.find_first_not_of(" \t");
  return i == std::string::npos || line[i] == '#' || (line[i] == '/' && i + 1 < line.size() && line[i + 1] == '/');
}

std::vector<std::string_view> splitWords(const std::string& line) {
  std::vector<std::string_view> w;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (std::isspace((unsigned char)line[i]) || line[i] == ',' || line[i] == ';')) ++i;
    size_t b = i;
    while (i < line.size() && !std::isspace((unsigned char)line[i]) && line[i] != ',' && line[i] != ';') ++i;
    if (i > b) w.emplace_back(line.data() + b, i - b);
  }
  return w;
}

class XyzReader final : public ScanReader {
 public:
  explicit XyzReader(const std::string& path) : ScanReader(path), src_(path) {
    header_.format = "xyz";
    header_.recordsKnown = false;
    // The first data line fixes the columns; a lone integer first (PTS point count) is skipped.
    while (src_.readLine(line_)) {
      ++lineNo_;
      if (isComment(line_)) continue;
      auto w = splitWords(line_);
      int64_t n;
      if (w.size() == 1 && parseInt64(w[0], n) && !sawCount_) {
        sawCount_ = true;
        header_.variant = "pts";
        continue;
      }
      columns_ = w.size();
      pending_ = true;
      break;
    }
    if (!pending_) throw InputError(path_, "no data lines (empty XYZ file)");
    if (columns_ < 3) throw InputError(path_, "line " + std::to_string(lineNo_) + ": expected at least 3 columns (x y z)");
    // Leica PTS: x y z intensity [r g b]. Otherwise columns 4-6 are a normal, or colours (x y z
    // r g b, CloudCompare's and many scanners' layout) when the first data line has them as
    // integers 0-255, not all 0 or 1.
    const bool pts = header_.variant == "pts" && (columns_ == 4 || columns_ == 7);
    if (pts) header_.attributes.emplace_back("intensity", ScalarType::Float64);
    first_ = pts ? 4 : 3;
    colours_ = pts ? columns_ == 7 : columns_ >= 6 && looksLikeColours(splitWords(line_), 3);
    header_.hasNormals = !pts && columns_ >= 6 && !colours_;
    if (colours_)
      for (const char* c : {"red", "green", "blue"}) header_.attributes.emplace_back(c, ScalarType::UInt8);
    const size_t named = pts ? columns_ : columns_ >= 6 ? 6 : 3;
    for (size_t c = named; c < columns_; ++c)
      header_.attributes.emplace_back("scalar_" + std::to_string(c - named), ScalarType::Float64);
    if (header_.variant.empty()) header_.variant = std::to_string(columns_) + " columns";
  }

  size_t readRecords(PointSet& chunk, size_t maxRecords) override {
    size_t n = 0;
    while (n < maxRecords) {
      if (!pending_) {
        if (!src_.readLine(line_)) break;
        ++lineNo_;
        if (isComment(line_)) continue;
      }
      pending_ = false;
      auto w = splitWords(line_);
      if (w.empty()) continue;
      if (w.size() != columns_)
        throw InputError(path_, "line " + std::to_string(lineNo_) + ": expected " + std::to_string(columns_) +
                                    " columns like the first data line, got " + std::to_string(w.size()));
      double v[64];
      if (columns_ > 64) throw InputError(path_, "line " + std::to_string(lineNo_) + ": more than 64 columns");
      for (size_t c = 0; c < columns_; ++c)
        if (!parseDouble(w[c], v[c]))
          throw InputError(path_, "line " + std::to_string(lineNo_) + ": '" + std::string(w[c]) + "' is not a number");
      chunk.positions.insert(chunk.positions.end(), v, v + 3);
      if (header_.hasNormals) {
        // A colour file whose first point is black read as normals: its colours would pass for
        // directions (made unit by the reader).
        if (looksLikeColours(w, 3))
          throw InputError(path_, "line " + std::to_string(lineNo_) + ": columns 4-6 (" + std::string(w[3]) + " " +
                                      std::string(w[4]) + " " + std::string(w[5]) +
                                      ") look like colours, but the first data line made them a normal: put a point "
                                      "whose colour has a value above 1 first, or drop the columns");
        for (int k = 3; k < 6; ++k) chunk.normals.push_back(float(v[k]));
      }
      if (colours_)
        for (size_t k = first_; k < first_ + 3; ++k)
          if (!(v[k] >= 0 && v[k] <= 255 && v[k] == std::floor(v[k])))
            throw InputError(path_, "line " + std::to_string(lineNo_) + ": column " + std::to_string(k + 1) + " is '" +
                                        std::string(w[k]) + "', where colours (integers 0-255) were expected" +
                                        (first_ == 3 ? " from the first data line (with a normal there, columns 4-6 "
                                                       "are normals: that line must not read as colours)"
                                                     : ""));
      // Attributes: PTS's intensity, the colours (if any), then the further columns.
      const size_t from = header_.hasNormals ? 6 : 3;
      for (size_t a = 0; a < chunk.attributes.size(); ++a) chunk.attributes[a].values.push_back(v[from + a]);
      ++n;
    }
    recordIndex_ += n;
    header_.records = recordIndex_;
    return n;
  }

 private:
  ByteSource src_;
  std::string line_;
  uint64_t lineNo_ = 0;
  size_t columns_ = 0;
  bool pending_ = false, sawCount_ = false;
  bool colours_ = false;  // columns first_ + 1 .. first_ + 3 are red, green, blue
  size_t first_ = 3;      // 4 for PTS, whose fourth column is the intensity

  /// Columns from..from+2 are integers 0-255, not all 0 or 1 (a unit normal's components are).
  static bool looksLikeColours(const std::vector<std::string_view>& w, size_t from) {
    bool aboveOne = false;
    for (size_t k = from; k < from + 3; ++k) {
      double x;
      if (!parseDouble(w[k], x) || !(x >= 0 && x <= 255) || x != std::floor(x)) return false;
      aboveOne = aboveOne || x > 1;
    }
    return aboveOne;
  }
};

/// Serves points parsed at open from memory (OBJ, OFF).
class InMemoryReader : public ScanReader {
 protected:
  using ScanReader::ScanReader;
  size_t readRecords(PointSet& chunk, size_t maxRecords) override {
    const size_t total = data_.size();
    const size_t n = std::min<size_t>(maxRecords, total - served_);
    for (size_t i = 0; i < n; ++i) {
      const size_t s = served_ + i;
      chunk.positions.insert(chunk.positions.end(), data_.positions.begin() + 3 * s, data_.positions.begin() + 3 * s + 3);
      if (header_.hasNormals)
        chunk.normals.insert(chunk.normals.end(), data_.normals.begin() + 3 * s, data_.normals.begin() + 3 * s + 3);
      for (size_t a = 0; a < chunk.attributes.size(); ++a) chunk.attributes[a].values.push_back(data_.attributes[a].values[s]);
    }
    served_ += n;
    recordIndex_ += n;
    return n;
  }
  std::vector<Triangle> readFaces() override { return std::move(data_.faces); }

  PointSet data_;
  size_t served_ = 0;
};

class ObjReader final : public InMemoryReader {
 public:
  explicit ObjReader(const std::string& path) : InMemoryReader(path) {
    ByteSource src(path);
    header_.format = "obj";
    std::string line;
    uint64_t lineNo = 0;
    std::vector<float> vn;
    std::vector<int64_t> normalOf;  // vertex -> vn index referenced by a face
    std::vector<int64_t> poly, polyN;
    bool anyColor = false;
    std::vector<double> colors;
    while (src.readLine(line)) {
      ++lineNo;
      if (isComment(line)) {
        if (!line.empty()) header_.comments.push_back(line);
        continue;
      }
      auto w = splitWords(line);
      if (w.empty()) continue;  // separators only (a vertical tab, commas): a blank line
      const std::string where = "line " + std::to_string(lineNo) + ": ";
      auto num = [&](size_t i) {
        double d;
        if (i >= w.size() || !parseDouble(w[i], d)) throw InputError(path_, where + "expected a number");
        return d;
      };
      if (w[0] == "v") {
        if (w.size() < 4) throw InputError(path_, where + "a vertex needs x y z");
        for (size_t k = 1; k <= 3; ++k) data_.positions.push_back(num(k));
        if (w.size() >= 7) {
          anyColor = true;
          colors.resize(3 * (data_.size() - 1), 0.0);
          for (size_t k = 4; k <= 6; ++k) colors.push_back(num(k));
        }
      } else if (w[0] == "vn") {
        if (w.size() < 4) throw InputError(path_, where + "a normal needs 3 numbers");
        for (size_t k = 1; k <= 3; ++k) vn.push_back(float(num(k)));
      } else if (w[0] == "f") {
        if (w.size() < 4) throw InputError(path_, where + "a face needs at least 3 vertices");
        poly.clear();
        polyN.clear();
        const int64_t nv = int64_t(data_.size()), nn = int64_t(vn.size() / 3);
        for (size_t k = 1; k < w.size(); ++k) {
          std::string_view t = w[k];
          const size_t s1 = t.find('/');
          int64_t vi;
          if (!parseInt64(t.substr(0, s1), vi) || vi == 0)
            throw InputError(path_, where + "bad face vertex '" + std::string(t) + "'");
          vi = vi < 0 ? nv + vi : vi - 1;  // negative indices count back from the last vertex
          if (vi < 0 || vi >= nv)
            throw InputError(path_, where + "face vertex index " + std::string(t.substr(0, s1)) + " out of range (" +
                                        std::to_string(nv) + " vertices so far)");
          poly.push_back(vi);
          int64_t ni = -1;
          if (s1 != std::string_view::npos) {
            const size_t s2 = t.find('/', s1 + 1);
            if (s2 != std::string_view::npos && s2 + 1 < t.size()) {
              if (!parseInt64(t.substr(s2 + 1), ni) || ni == 0)
                throw InputError(path_, where + "bad normal index in '" + std::string(t) + "'");
              ni = ni < 0 ? nn + ni : ni - 1;
              if (ni < 0 || ni >= nn) throw InputError(path_, where + "normal index out of range in '" + std::string(t) + "'");
            }
          }
          polyN.push_back(ni);
        }
        for (size_t k = 1; k + 1 < poly.size(); ++k)
          data_.faces.push_back({uint32_t(poly[0]), uint32_t(poly[k]), uint32_t(poly[k + 1])});
        normalOf.resize(data_.size(), -1);
        for (size_t k = 0; k < poly.size(); ++k)
          if (polyN[k] >= 0) normalOf[size_t(poly[k])] = polyN[k];
      }
      // vt, g, o, s, usemtl, mtllib, l, p: not geometry of points; ignored.
    }
    if (data_.size() == 0) throw InputError(path_, "no vertices (empty OBJ file)");
    normalOf.resize(data_.size(), -1);
    const size_t nn = vn.size() / 3;
    bool haveAll = nn > 0 && std::all_of(normalOf.begin(), normalOf.end(), [](int64_t v) { return v >= 0; });
    if (!haveAll && nn == data_.size()) {  // no f/vn references: vn pair with v by index
      for (size_t i = 0; i < nn; ++i) normalOf[i] = int64_t(i);
      haveAll = true;
    }
    if (haveAll) {
      header_.hasNormals = true;
      data_.normals.resize(3 * data_.size());
      for (size_t i = 0; i < data_.size(); ++i)
        for (int k = 0; k < 3; ++k) data_.normals[3 * i + size_t(k)] = vn[3 * size_t(normalOf[i]) + size_t(k)];
    }
    if (anyColor) {
      colors.resize(3 * data_.size(), 0.0);
      const char* names[3] = {"red", "green", "blue"};
      for (int k = 0; k < 3; ++k) {
        Attribute a{names[k], ScalarType::Float32, {}};
        for (size_t i = 0; i < data_.size(); ++i) a.values.push_back(colors[3 * i + size_t(k)]);
        header_.attributes.emplace_back(a.name, a.type);
        data_.attributes.push_back(std::move(a));
      }
    }
    header_.records = data_.size();
    header_.faceRecords = data_.faces.size();
    header_.variant = data_.faces.empty() ? "points" : "mesh";
  }
};

class OffReader final : public InMemoryReader {
 public:
  explicit OffReader(const std::string& path) : InMemoryReader(path) {
    ByteSource src(path);
    header_.format = "off";
    // Comments may appear anywhere: strip them token-wise by reading whole lines ourselves.
    std::vector<std::string> tokens;
    std::vector<uint64_t> lines;
    {
      std::string line;
      uint64_t n = 0;
      while (src.readLine(line)) {
        ++n;
        const size_t hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        for (auto w : splitWords(line)) {
          tokens.emplace_back(w);
          lines.push_back(n);
        }
      }
    }
    size_t t = 0;
    auto where = [&](size_t i) { return "line " + std::to_string(i < lines.size() ? lines[i] : lines.empty() ? 0 : lines.back()) + ": "; };
    if (tokens.empty()) throw InputError(path_, "empty OFF file");
    std::string magic = tokens[t];
    bool color = false, normals = false;
    if (magic.size() >= 3 && magic.compare(magic.size() - 3, 3, "OFF") == 0) {
      const std::string prefix = magic.substr(0, magic.size() - 3);
      for (char c : prefix) {
        if (c == 'C') color = true;
        else if (c == 'N') normals = true;
        else if (c == 'S' || c == 'T' || c == '4' || c == 'n')
          throw InputError(path_, "unsupported OFF variant '" + magic + "' (OFF, COFF, NOFF and CNOFF are read)");
        else throw InputError(path_, "not an OFF file (first keyword '" + magic + "')");
      }
      ++t;
    } else {
      throw InputError(path_, "not an OFF file (first keyword '" + magic + "')");
    }
    header_.variant = magic;
    auto integer = [&](const char* what) {
      int64_t v;
      if (t >= tokens.size()) throw InputError(path_, std::string("truncated: missing ") + what);
      if (!parseInt64(tokens[t], v)) throw InputError(path_, where(t) + what + " '" + tokens[t] + "' is not an integer");
      if (v < 0) throw InputError(path_, where(t) + "negative " + what + " " + tokens[t]);
      ++t;
      return v;
    };
    auto number = [&](const std::string& what) {
      double v;
      if (t >= tokens.size()) throw InputError(path_, "truncated in " + what);
      if (!parseDouble(tokens[t], v)) throw InputError(path_, where(t) + what + ": '" + tokens[t] + "' is not a number");
      ++t;
      return v;
    };
    const int64_t nv = integer("vertex count"), nf = integer("face count");
    integer("edge count");
    if (uint64_t(nv) > tokens.size()) throw InputError(path_, "truncated: " + std::to_string(nv) + " vertices announced");
    header_.hasNormals = normals;
    data_.positions.reserve(size_t(3 * nv));
    // Colour columns vary (RGB or RGBA, ints or floats): use the line structure to count them.
    std::vector<Attribute> rgb = {{"red", ScalarType::Float32, {}}, {"green", ScalarType::Float32, {}}, {"blue", ScalarType::Float32, {}}};
    for (int64_t v = 0; v < nv; ++v) {
      const std::string what = "vertex " + std::to_string(v);
      const uint64_t line = t < lines.size() ? lines[t] : 0;
      for (int k = 0; k < 3; ++k) data_.positions.push_back(number(what));
      if (normals)
        for (int k = 0; k < 3; ++k) data_.normals.push_back(float(number(what)));
      if (color) {
        for (int k = 0; k < 3; ++k) rgb[size_t(k)].values.push_back(number(what));
        if (t < lines.size() && lines[t] == line) ++t;  // alpha
      }
    }
    for (int64_t f = 0; f < nf; ++f) {
      const uint64_t line = t < lines.size() ? lines[t] : 0;
      const int64_t n = integer(("face " + std::to_string(f) + " size").c_str());
      if (n < 3) throw InputError(path_, "face " + std::to_string(f) + ": a face needs at least 3 vertices");
      // Checked before allocating: a size of 2e10 must be a truncation, not 160 GB (fuzz_scan_readers).
      if (uint64_t(n) > tokens.size() - t)
        throw InputError(path_, "truncated: face " + std::to_string(f) + " announces " + std::to_string(n) +
                                    " vertices, the file holds " + std::to_string(tokens.size() - t) + " more numbers");
      std::vector<int64_t> idx(static_cast<size_t>(n));
      for (auto& i : idx) {
        i = integer(("face " + std::to_string(f) + " index").c_str());
        if (i >= nv)
          throw InputError(path_, "face " + std::to_string(f) + ": vertex index " + std::to_string(i) + " out of range (" +
                                      std::to_string(nv) + " vertices)");
      }
      for (size_t k = 1; k + 1 < idx.size(); ++k)
        data_.faces.push_back({uint32_t(idx[0]), uint32_t(idx[k]), uint32_t(idx[k + 1])});
      while (t < lines.size() && lines[t] == line) ++t;  // optional face colour
    }
    // The rule of the PLY reader: only whitespace (and, in OFF, comments) may follow the last
    // face; more means a count that is too small or appended data, which reading on would drop.
    if (t < tokens.size())
      throw InputError(path_, "text after the last face at " + where(t).substr(0, where(t).size() - 2) + " ('" +
                                  tokens[t].substr(0, 20) + "'; the header announces " + std::to_string(nv) +
                                  " vertices and " + std::to_string(nf) + " faces)");
    if (color)
      for (auto& a : rgb) {
        header_.attributes.emplace_back(a.name, a.type);
        data_.attributes.push_back(std::move(a));
      }
    header_.records = data_.size();
    header_.faceRecords = data_.faces.size();
  }
};

}  // namespace

std::unique_ptr<ScanReader> openXyz(const std::string& path) { return std::make_unique<XyzReader>(path); }
std::unique_ptr<ScanReader> openObj(const std::string& path) { return std::make_unique<ObjReader>(path); }
std::unique_ptr<ScanReader> openOff(const std::string& path) { return std::make_unique<OffReader>(path); }

}  // namespace mscale::io
