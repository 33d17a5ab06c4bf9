// How far the coarse-scale subsampling of `mscale analyze` moves the decomposition levels:
// compares two analyze outputs of one input (default and --exact) level by level, in units of
// t_l, for interior and border points separately (issue 13 §2; README "Speed-up at coarse
// scales"). A point is on the border at scale t when the centroid of its neighbours within t
// lies farther than 0.2 t from it (0 inside a uniform sheet, 4 t / 3 pi = 0.42 t at the edge
// of a half-plane). Usage: subsample_error DEFAULT.h5 EXACT.h5 [every-nth-point]
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mscale/io/hdf5_store.h"
#include "mscale/spatial/kd_tree.h"

using namespace mscale;

namespace {
struct Levels {
  std::vector<double> t, base, position;
  std::vector<float> disp;
  std::vector<uint8_t> status;
  size_t n = 0, L = 0;
};

Levels load(const std::string& path) {
  io::StoreReader r(path);
  Levels v;
  v.t = r.readDouble("/scales/t");
  v.base = r.readDouble("/multiscale/base");
  v.disp = r.readFloat("/multiscale/displacement");
  v.position = r.readDouble("/points/position");
  v.status = r.readUInt8("/gls/status");
  v.L = v.t.size();
  v.n = v.base.size() / 3;
  return v;
}

struct Stats {
  std::vector<double> e;
  void print(const char* what) {
    if (e.empty()) {
      std::printf("  %-8s none\n", what);
      return;
    }
    std::sort(e.begin(), e.end());
    double mean = 0;
    for (double x : e) mean += x;
    mean /= double(e.size());
    std::printf("  %-8s %9zu samples  mean %.2e t  p99 %.2e t  p99.9 %.2e t  max %.2e t\n", what, e.size(), mean,
                e[size_t(0.99 * double(e.size() - 1))], e[size_t(0.999 * double(e.size() - 1))], e.back());
  }
};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: subsample_error DEFAULT.h5 EXACT.h5 [every-nth-point]\n");
    return 2;
  }
  const Levels a = load(argv[1]), b = load(argv[2]);
  const size_t every = argc > 3 ? size_t(std::atoll(argv[3])) : 1;
  if (a.n != b.n || a.L != b.L || a.t != b.t) {
    std::fprintf(stderr, "subsample_error: the two files are not analyses of one input at the same scales\n");
    return 2;
  }
  const size_t n = a.n, L = a.L;
  const spatial::KdTree tree(a.position.data(), nullptr, n);
  std::vector<size_t> sample;
  for (size_t i = 0; i < n; i += every) sample.push_back(i);
  // Per sampled point and level: the error |P^l_a - P^l_b| / t_l and the border flag.
  std::vector<float> err(sample.size() * L);
  std::vector<uint8_t> border(sample.size() * L);
  // Whether either run's projection hit the iteration cap, left the support or lost its fit at
  // this level or a finer one (P^l depends on them): an ill-posed projection (thin parts such as
  // the bunny's ears at coarse scales), not a subsampling error.
  std::vector<uint8_t> capped(sample.size() * L);
  tbb::parallel_for(size_t(0), sample.size(), [&](size_t s) {
    const size_t i = sample[s];
    std::vector<spatial::Neighbor> nb;
    tree.radiusUnsorted(&a.position[3 * i], a.t[0], nb);
    std::vector<double> d2(nb.size());
    double pa[3], pb[3];
    bool bad = false;
    for (size_t l = L; l-- > 0;) {
      bad = bad || ((a.status[i * L + l] | b.status[i * L + l]) & (4 | 8 | 16));
      capped[s * L + l] = bad;
    }
    for (int k = 0; k < 3; ++k) pa[k] = a.base[3 * i + size_t(k)], pb[k] = b.base[3 * i + size_t(k)];
    for (size_t l = 0; l < L; ++l) {
      double e2 = 0;
      for (int k = 0; k < 3; ++k) e2 += (pa[k] - pb[k]) * (pa[k] - pb[k]);
      err[s * L + l] = float(std::sqrt(e2) / a.t[l]);
      double c[3] = {0, 0, 0};
      size_t m = 0;
      for (const auto& q : nb) {
        if (!(q.d2 <= a.t[l] * a.t[l])) continue;
        for (int k = 0; k < 3; ++k) c[k] += a.position[3 * q.index + size_t(k)] - a.position[3 * i + size_t(k)];
        ++m;
      }
      const double off = m ? std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / double(m) : 0;
      border[s * L + l] = off > 0.2 * a.t[l];
      // P^{l+1} = P^l + D^l.
      for (int k = 0; k < 3; ++k)
        pa[k] += double(a.disp[(i * L + l) * 3 + size_t(k)]), pb[k] += double(b.disp[(i * L + l) * 3 + size_t(k)]);
    }
  });
  std::printf("levels P^l, %zu of %zu points, %zu levels (t %.4g .. %.4g)\n", sample.size(), n, L, a.t.front(), a.t.back());
  // Statistics over the levels where the two files differ: the subsampled ones.
  Stats all[2], converged[2];
  for (size_t l = 0; l < L; ++l) {
    float differ = 0;
    for (size_t s = 0; s < sample.size(); ++s) differ = std::max(differ, err[s * L + l]);
    if (!(differ > 1e-6f)) continue;  // not subsampled: the same up to rounding
    Stats lv[2];
    for (size_t s = 0; s < sample.size(); ++s) {
      lv[border[s * L + l]].e.push_back(err[s * L + l]);
      all[border[s * L + l]].e.push_back(err[s * L + l]);
      if (!capped[s * L + l]) converged[border[s * L + l]].e.push_back(err[s * L + l]);
    }
    double worst = 0;
    for (auto& x : lv[0].e) worst = std::max(worst, x);
    double worstB = 0;
    for (auto& x : lv[1].e) worstB = std::max(worstB, x);
    std::printf("  level %2zu t %.4g: interior max %.2e t, border (%zu) max %.2e t\n", l, a.t[l], worst, lv[1].e.size(), worstB);
  }
  std::printf("over the levels that differ:\n");
  all[0].print("interior");
  all[1].print("border");
  std::printf("the same where both projections converged (no status 4, 8, 16 at or below the level):\n");
  converged[0].print("interior");
  converged[1].print("border");
  return 0;
}
