#include "mscale/app/view_data.h"

#include <algorithm>

#include "mscale/core/error.h"
#include "mscale/io/hdf5_store.h"
#include "mscale/io/store_attributes.h"

namespace mscale::app {

namespace {
constexpr uint64_t kBlock = 1 << 16;

/// Calls visit(k, row) for each rows[k] of an N x width dataset read as float, one 65536-row
/// block at a time (rows sorted): a 1M-point store is never read whole into memory.
template <class Visit>
void forRows(const io::StoreReader& r, const std::string& dataset, const std::vector<uint32_t>& rows, size_t width,
             bool uint8, Visit visit) {
  const uint64_t n = r.dims(dataset)[0];
  size_t k = 0;
  std::vector<float> block;
  while (k < rows.size()) {
    const uint64_t row0 = rows[k] / kBlock * kBlock, count = std::min(kBlock, n - row0);
    if (uint8) {
      const auto b = r.readUInt8(dataset, row0, count);
      block.assign(b.begin(), b.end());
    } else {
      block = r.readFloat(dataset, row0, count);
    }
    for (; k < rows.size() && rows[k] < row0 + count; ++k) visit(k, &block[(rows[k] - row0) * width]);
  }
}

struct FieldSource {
  const char* name;
  const char* dataset;
  bool uint8;
};
const FieldSource kFields[] = {{"kappa", "/gls/kappa", false},
                               {"beta", "/pertinence/beta", false},
                               {"nu", "/gls/variation", false},
                               {"status", "/gls/status", true}};

/// S_b of one row (L x 3 displacements) for each band: double sums stored as float.
void sumBands(const float* d, const std::vector<multiscale::LevelRange>& bands, float* out) {
  for (size_t b = 0; b < bands.size(); ++b) {
    if (bands[b].empty()) continue;
    double s[3] = {0, 0, 0};
    for (int l = bands[b].first; l <= bands[b].last; ++l)
      for (int c = 0; c < 3; ++c) s[c] += double(d[3 * size_t(l) + size_t(c)]);
    for (int c = 0; c < 3; ++c) out[3 * b + size_t(c)] = float(s[c]);
  }
}

void checkBands(const std::vector<multiscale::LevelRange>& bands, size_t L, const std::string& name) {
  for (const auto& b : bands)
    if (!b.empty() && (b.first < 0 || size_t(b.last) >= L))
      throw UsageError("a band reaches beyond the " + std::to_string(L) + " levels of " + name);
}
}  // namespace

std::vector<uint32_t> strideRows(size_t n, size_t budget) {
  const size_t stride = budget == 0 || n <= budget ? 1 : (n + budget - 1) / budget;
  std::vector<uint32_t> rows;
  rows.reserve((n + stride - 1) / stride);
  for (size_t i = 0; i < n; i += stride) rows.push_back(uint32_t(i));
  return rows;
}

std::vector<float> bandSums(const multiscale::Analysis& a, const std::vector<multiscale::LevelRange>& bands,
                            const std::vector<uint32_t>& rows) {
  const size_t L = a.t.size(), B = bands.size();
  checkBands(bands, L, a.path);
  io::StoreReader r(a.path);
  std::vector<float> out(rows.size() * B * 3, 0.0f);
  forRows(r, "/multiscale/displacement", rows, L * 3, false,
          [&](size_t k, const float* d) { sumBands(d, bands, &out[k * B * 3]); });
  return out;
}

std::vector<float> displacementRows(const multiscale::Analysis& a, const std::vector<uint32_t>& rows) {
  const size_t L = a.t.size();
  io::StoreReader r(a.path);
  std::vector<float> out(rows.size() * L * 3);
  forRows(r, "/multiscale/displacement", rows, L * 3, false,
          [&](size_t k, const float* d) { std::copy(d, d + L * 3, &out[k * L * 3]); });
  return out;
}

std::vector<float> bandSums(const std::vector<float>& displacement, size_t L, const std::vector<multiscale::LevelRange>& bands) {
  checkBands(bands, L, "the analysis");
  const size_t n = displacement.size() / (3 * L), B = bands.size();
  std::vector<float> out(n * B * 3, 0.0f);
  for (size_t k = 0; k < n; ++k) sumBands(&displacement[k * L * 3], bands, &out[k * B * 3]);
  return out;
}

std::vector<std::string> levelFields(const multiscale::Analysis& a) {
  const io::StoreReader r(a.path);
  std::vector<std::string> names;
  for (const auto& f : kFields)
    if (r.has(f.dataset) && r.dims(f.dataset) == std::vector<uint64_t>{a.points(), a.t.size()}) names.push_back(f.name);
  return names;
}

std::vector<float> levelField(const multiscale::Analysis& a, const std::string& name, size_t level,
                              const std::vector<uint32_t>& rows) {
  const size_t L = a.t.size();
  if (level >= L) throw UsageError("level " + std::to_string(level) + " out of range (" + std::to_string(L) + " levels)");
  const FieldSource* f = nullptr;
  for (const auto& s : kFields)
    if (name == s.name) f = &s;
  if (!f) throw UsageError("unknown field '" + name + "' (kappa, beta, nu, status)");
  const io::StoreReader r(a.path);
  if (!r.has(f->dataset) || r.dims(f->dataset) != std::vector<uint64_t>{a.points(), L})
    throw InputError(a.path, std::string("no N x L ") + f->dataset);
  std::vector<float> out(rows.size());
  forRows(r, f->dataset, rows, L, f->uint8, [&](size_t k, const float* row) { out[k] = row[level]; });
  return out;
}

std::vector<float> rgbColours(const multiscale::Analysis& a, const std::vector<uint32_t>& rows) {
  const io::StoreReader r(a.path);
  auto atts = io::readAttributes(r, a.path, a.points());
  const Attribute* c[3] = {nullptr, nullptr, nullptr};
  const char* names[3] = {"red", "green", "blue"};
  for (const auto& att : atts)
    for (int k = 0; k < 3; ++k)
      if (att.name == names[k]) c[k] = &att;
  if (!c[0] || !c[1] || !c[2]) return {};
  std::vector<float> out(rows.size() * 3);
  for (int k = 0; k < 3; ++k) {
    double scale = 1;
    if (c[k]->type == ScalarType::UInt8) scale = 255;
    else if (c[k]->type == ScalarType::UInt16) scale = 65535;
    else if (!c[k]->values.empty() && *std::max_element(c[k]->values.begin(), c[k]->values.end()) > 1) scale = 255;
    for (size_t i = 0; i < rows.size(); ++i) out[3 * i + size_t(k)] = float(c[k]->values[rows[i]] / scale);
  }
  return out;
}

}  // namespace mscale::app
