#include "mscale/salient/salient_features.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

namespace mscale::salient {

namespace {
/// Running grade of a cluster: sums that give the mean, variance and area in O(1) per join.
struct Grade {
  double sum = 0, sumSq = 0, area = 0;
  size_t n = 0;
  double value(const FeatureOptions& o, double scaleArea) const {
    const double mean = n ? sum / double(n) : 0;
    const double var = n ? std::max(0.0, sumSq / double(n) - mean * mean) : 0;
    return o.wCurvature * mean + o.wVariance * var + o.wSize * mean * std::min(1.0, area / scaleArea);
  }
};
}  // namespace

std::vector<Feature> extractFeatures(const mesh::SurfaceMesh& m, const std::vector<SurfaceDescriptor>& D,
                                     const std::vector<volume::CurvatureEstimate>& est,
                                     const std::vector<double>& vertexArea, double r, const FeatureOptions& o) {
  const size_t V = m.vertexCount(), n = D.size();
  std::vector<Feature> out;
  if (n == 0) return out;
  // Which descriptors hold each vertex, then descriptor adjacency (shared vertex or edge).
  std::vector<std::vector<uint32_t>> holders(V);
  for (size_t d = 0; d < n; ++d)
    for (uint32_t v : D[d].vertices) holders[v].push_back(uint32_t(d));
  std::vector<std::set<uint32_t>> adjacent(n);
  auto link = [&](const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
    for (uint32_t x : a)
      for (uint32_t y : b)
        if (x != y) adjacent[x].insert(y), adjacent[y].insert(x);
  };
  for (size_t v = 0; v < V; ++v) link(holders[v], holders[v]);
  for (size_t e = 0; e < m.edgeCount(); ++e) link(holders[m.edge(e)[0]], holders[m.edge(e)[1]]);

  std::vector<double> values(n);
  for (size_t d = 0; d < n; ++d) values[d] = D[d].value;
  std::nth_element(values.begin(), values.begin() + long(0.95 * double(n - 1)), values.end());
  double maxValue = values[size_t(0.95 * double(n - 1))];
  if (!(maxValue > 0)) maxValue = *std::max_element(values.begin(), values.end());
  if (!(maxValue > 0)) maxValue = 1;
  const double totalArea = M_PI * (o.sizeRadii * r) * (o.sizeRadii * r);
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return D[a].value > D[b].value; });
  std::vector<uint8_t> taken(n, 0);
  for (uint32_t seed : order) {
    if (taken[seed]) continue;
    Feature f;
    Grade g;
    auto join = [&](uint32_t d) {
      const double c = D[d].value / maxValue;
      g.sum += c, g.sumSq += c * c, g.area += D[d].area, ++g.n;
      taken[d] = 1;
      f.descriptors.push_back(d);
    };
    join(seed);
    std::set<uint32_t> frontier;
    for (uint32_t a : adjacent[seed])
      if (!taken[a]) frontier.insert(a);
    for (;;) {
      const double now = g.value(o, totalArea);
      double bestGain = -1;
      uint32_t best = 0;
      for (uint32_t a : frontier) {  // ascending index: ties go to the lower one
        Grade h = g;
        const double c = D[a].value / maxValue;
        h.sum += c, h.sumSq += c * c, h.area += D[a].area, ++h.n;
        const double gain = h.value(o, totalArea) - now;
        if (gain > bestGain) bestGain = gain, best = a;
      }
      if (frontier.empty() || !(bestGain > o.minGain)) break;
      frontier.erase(best);
      join(best);
      for (uint32_t a : adjacent[best])
        if (!taken[a]) frontier.insert(a);
    }
    std::vector<uint8_t> in(V, 0);
    for (uint32_t d : f.descriptors)
      for (uint32_t v : D[d].vertices) in[v] = 1;
    double h = 0, area = 0;
    for (size_t v = 0; v < V; ++v)
      if (in[v]) {
        f.vertices.push_back(uint32_t(v));
        if (est[v].status == volume::CurvatureStatus::Ok) h += vertexArea[v] * est[v].mean, area += vertexArea[v];
      }
    f.meanCurvature = area > 0 ? h / area : 0;
    f.concave = f.meanCurvature < 0;
    f.grade = g.value(o, totalArea) * (f.concave ? o.concaveFactor : 1.0);
    out.push_back(std::move(f));
  }
  std::stable_sort(out.begin(), out.end(), [](const Feature& a, const Feature& b) { return a.grade > b.grade; });
  const size_t top = std::min(o.maxSalient, size_t(std::ceil(o.topFraction * double(out.size()))));
  for (size_t i = 0; i < out.size(); ++i)
    out[i].salient = i < o.maxSalient && (o.minGrade > 0 ? out[i].grade >= o.minGrade : i < top);
  return out;
}

std::vector<double> vertexSaliency(size_t V, const std::vector<Feature>& features) {
  std::vector<double> s(V, 0.0);
  std::vector<uint8_t> set(V, 0);
  for (const auto& f : features) {  // best grade first: the first salient holder wins
    if (!f.salient || f.vertices.empty()) continue;
    for (uint32_t v : f.vertices)
      if (!set[v]) s[v] = f.grade / double(f.vertices.size()), set[v] = 1;
  }
  return s;
}

}  // namespace mscale::salient
