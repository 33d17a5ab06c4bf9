// Stanford scanalyze .conf: range scans listed with their poses ("bmesh FILE tx ty tz qx qy qz qw"),
// read one after the other and registered: p' = R(q)^T p + t, with R(q) the rotation of the unit
// quaternion (x, y, z, w). The transpose was settled on the data: with it bun045 lands on bun000
// with a median nearest-point gap of 0.33 mm (29 mm unregistered); with R(q) it does not.
#include <cmath>
#include <fstream>
#include <sstream>

#include "mscale/core/error.h"
#include "mscale/io/format_readers.h"

namespace mscale::io {
namespace {

struct Pose {
  std::string file;
  double t[3];
  double R[3][3];
};

class ConfReader final : public ScanReader {
 public:
  explicit ConfReader(const std::string& path) : ScanReader(path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "cannot open");
    const size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
    std::string line;
    uint64_t lineNo = 0;
    while (std::getline(in, line)) {
      ++lineNo;
      std::istringstream ss(line);
      std::string key;
      if (!(ss >> key) || key != "bmesh") continue;  // camera, mesh, comments: not scans
      Pose p;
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
      p.file = dir + "/" + p.file;
      poses_.push_back(p);
    }
    if (poses_.empty()) throw InputError(path, "no 'bmesh' lines: not a scanalyze .conf");
    header_.format = "conf";
    header_.variant = std::to_string(poses_.size()) + " registered scans";
    // Counts and normals from the scans' own headers; only what all scans share is kept.
    bool normals = true;
    for (const auto& p : poses_) {
      auto r = openScan(p.file);
      header_.records += r->header().records;
      normals = normals && r->header().hasNormals;
    }
    header_.hasNormals = normals;
  }

  size_t readRecords(PointSet& chunk, size_t maxRecords) override {
    while (current_ < poses_.size()) {
      if (!reader_) reader_ = openScan(poses_[current_].file);
      const size_t got = reader_->read(part_, maxRecords);
      if (got == 0) {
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
  std::vector<Pose> poses_;
  size_t current_ = 0;
  std::unique_ptr<ScanReader> reader_;
  PointSet part_;
};

}  // namespace

std::unique_ptr<ScanReader> openConf(const std::string& path) { return std::make_unique<ConfReader>(path); }

}  // namespace mscale::io
