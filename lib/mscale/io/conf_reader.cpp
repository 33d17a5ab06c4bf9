// Stanford scanalyze .conf: range scans listed with their poses ("bmesh FILE tx ty tz qx qy qz qw"),
// read one after the other and registered: p' = R(q)^T p + t, with R(q) the rotation of the unit
// quaternion (x, y, z, w). The transpose was settled on the data: with it bun045 lands on bun000
// with a median nearest-point gap of 0.33 mm (29 mm unregistered); with R(q) it does not.
// A .conf may list .conf files (read as one registered scan each); a cycle, or nesting deeper
// than kMaxConfNesting, is refused with the chain of files rather than recursing until the
// stack or the memory runs out.
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "mscale/core/error.h"
#include "mscale/io/format_readers.h"

namespace mscale::io {
namespace {

struct Pose {
  std::string file;
  uint64_t line;  // of its bmesh line, for messages
  double t[3];
  double R[3][3];
};

class ConfReader final : public ScanReader {
 public:
  ConfReader(const std::string& path, const ConfChain& outer) : ScanReader(path), chain_(outer) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) throw InputError(path, "not a regular file");
    chain_.ids.emplace_back(st.st_dev, st.st_ino);
    chain_.paths.push_back(path);
    std::ifstream in(path);
    if (!in) throw InputError(path, "cannot open");
    // Scan names are relative to the .conf's folder unless absolute.
    const size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
    std::string line;
    uint64_t lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      std::istringstream ss(line);
      std::string key;
      if (!(ss >> key) || key != "bmesh") continue;  // camera, mesh, comments: not scans
      Pose p;
      p.line = lineNo;
      double q[4];
      if (!(ss >> p.file >> p.t[0] >> p.t[1] >> p.t[2] >> q[0] >> q[1] >> q[2] >> q[3]))
        throw InputError(path, "line " + std::to_string(lineNo) + ": expected 'bmesh FILE tx ty tz qx qy qz qw'");
      const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(n > 0.5 && n < 2)) throw InputError(path, "line " + std::to_string(lineNo) + ": not a unit quaternion");
      const double x = q[0] / n, y = q[1] / n, z = q[2] / n, w = q[3] / n;
      const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                              {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                              {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) p.R[r][c] = R[c][r];  // R(q)^T: see the header comment
      if (p.file[0] != '/') p.file = dir + p.file;
      poses_.push_back(p);
    }
    if (poses_.empty()) throw InputError(path, "no 'bmesh' lines: not a scanalyze .conf");
    header_.format = "conf";
    header_.variant = std::to_string(poses_.size()) + " registered scans";
    // Counts and normals from the scans' own headers; only what all scans share is kept.
    bool normals = true;
    for (const auto& p : poses_) {
      auto r = openMember(p);
      header_.records += r->header().records;
      normals = normals && r->header().hasNormals;
    }
    header_.hasNormals = normals;
  }

  size_t readRecords(PointSet& chunk, size_t maxRecords) override {
    while (current_ < poses_.size()) {
      if (!reader_) reader_ = openMember(poses_[current_]);
      const size_t got = reader_->read(part_, maxRecords);
      if (got == 0) {
        // The scan's faces are not kept, but its tail is read like a lone scan's: a broken one
        // (e.g. records after a PLY's last element) must fail here too.
        reader_->readFaces();
        reader_.reset();
        ++current_;
        continue;
      }
      const Pose& p = poses_[current_];
      for (size_t i = 0; i < got; ++i) {
        const double* v = part_.position(i);
        for (int r = 0; r < 3; ++r)
          chunk.positions.push_back(p.R[r][0] * v[0] + p.R[r][1] * v[1] + p.R[r][2] * v[2] + p.t[r]);
        if (header_.hasNormals) {
          const float* n = part_.normal(i);
          for (int r = 0; r < 3; ++r)
            chunk.normals.push_back(float(p.R[r][0] * n[0] + p.R[r][1] * n[1] + p.R[r][2] * n[2]));
        }
      }
      recordIndex_ += got;
      return got;
    }
    return 0;
  }

 private:
  /// Opens a listed scan; a nested .conf gets the chain of the files around it.
  std::unique_ptr<ScanReader> openMember(const Pose& p) const {
    const std::string where = "line " + std::to_string(p.line) + ": ";
    struct stat st;
    if (::stat(p.file.c_str(), &st) == 0)  // a missing file is reported by the reader below
      for (const auto& id : chain_.ids)
        if (id.first == st.st_dev && id.second == st.st_ino)
          throw InputError(path_, where + "lists " + p.file + ", which is already being read: " + chainTo(p.file) +
                                      " (a cycle)");
    if (lowerExtension(p.file) != "conf") {
      // The scan's own error ("x.ply: cannot open: ...") with the line of the .conf that lists it.
      try {
        return openScan(p.file);
      } catch (const InputError& e) {
        throw InputError(path_, where + "bmesh " + p.file + ": " + e.what());
      }
    }
    if (chain_.ids.size() >= kMaxConfNesting)
      throw InputError(path_, where + ".conf files nest deeper than " + std::to_string(kMaxConfNesting) + ": " +
                                  chainTo(p.file));
    return openConf(p.file, chain_);
  }

  /// "a.conf -> b.conf -> next": the .conf files open, outermost first, then `next`.
  std::string chainTo(const std::string& next) const {
    std::string s;
    for (const auto& f : chain_.paths) s += f + " -> ";
    return s + next;
  }

  ConfChain chain_;  // the files open around this one, and this one last
  std::vector<Pose> poses_;
  size_t current_ = 0;
  std::unique_ptr<ScanReader> reader_;
  PointSet part_;
};

}  // namespace

std::unique_ptr<ScanReader> openConf(const std::string& path, const ConfChain& outer) {
  return std::make_unique<ConfReader>(path, outer);
}

}  // namespace mscale::io
