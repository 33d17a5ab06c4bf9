#include "mscale/salient/spin_image.h"
#include "mscale/core/error.h"

#include <cmath>

namespace mscale::salient {

std::vector<double> spinImage(const std::vector<double>& P, const std::vector<uint32_t>& vertices,
                              const std::vector<double>& weight, const std::array<double, 3>& p,
                              const std::array<double, 3>& n, double support, const SpinImageOptions& o) {
  const size_t W = o.width, rows = W + 1, cols = 2 * W + 1;
  if (W == 0 || !(support > 0)) throw UsageError("spinImage: width and support must be positive");
  const double b = support / double(W);
  std::vector<double> img(rows * cols, 0.0);
  double total = 0;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const double* x = &P[3 * size_t(vertices[i])];
    const double d[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
    const double beta = n[0] * d[0] + n[1] * d[1] + n[2] * d[2];
    const double alpha = std::sqrt(std::max(0.0, d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - beta * beta));
    const double fa = alpha / b, fb = (beta + support) / b;  // row, column coordinates
    const size_t ia = size_t(std::floor(fa)), ib = size_t(std::floor(fb));
    if (fa < 0 || fb < 0 || ia >= rows - 1 || ib >= cols - 1) continue;
    const double ta = fa - double(ia), tb = fb - double(ib), w = weight.empty() ? 1.0 : weight[i];
    img[ia * cols + ib] += w * (1 - ta) * (1 - tb);
    img[ia * cols + ib + 1] += w * (1 - ta) * tb;
    img[(ia + 1) * cols + ib] += w * ta * (1 - tb);
    img[(ia + 1) * cols + ib + 1] += w * ta * tb;
    total += w;
  }
  if (total > 0)
    for (double& v : img) v /= total;
  return img;
}

double spinCorrelation(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.empty()) throw UsageError("spinCorrelation: images of different layouts");
  const double N = double(a.size());
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (size_t i = 0; i < a.size(); ++i) sa += a[i], sb += b[i], saa += a[i] * a[i], sbb += b[i] * b[i], sab += a[i] * b[i];
  const double den = std::sqrt(std::max(0.0, (N * saa - sa * sa) * (N * sbb - sb * sb)));
  return den > 0 ? (N * sab - sa * sb) / den : 0.0;
}

}  // namespace mscale::salient
