#include "mscale/plot/ticks.h"
#include "mscale/core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mscale::plot {

namespace {

/// Heckbert's nice number: 1, 2, 5 or 10 times a power of ten, nearest to x.
double nice(double x) {
  const double e = std::floor(std::log10(x)), f = x / std::pow(10.0, e);
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * std::pow(10.0, e);
}

/// "1.2e+04" -> "1.2e4", "3e-05" -> "3e-5": the exponent without its padding.
std::string tidyExponent(std::string s) {
  const size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e), exp = s.substr(e + 1);
  const bool neg = !exp.empty() && exp[0] == '-';
  if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) exp.erase(0, 1);
  while (exp.size() > 1 && exp[0] == '0') exp.erase(0, 1);
  return mant + "e" + (neg ? "-" : "") + exp;
}

std::vector<Tick> linearTicks(double lo, double hi, int target, Scale labelsOn) {
  // The 1, 2 or 5 x 10^k step whose tick count is nearest the target (ties: the larger step).
  const double raw = (hi - lo) / std::max(1, target - 1);
  double step = nice(raw);
  long best = -1;
  for (int e = int(std::floor(std::log10(raw))) - 1; e <= int(std::floor(std::log10(raw))) + 1; ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      const double st = m * std::pow(10.0, e);
      const long n = long(std::floor(hi / st + 1e-9) - std::ceil(lo / st - 1e-9)) + 1;
      const long miss = std::labs(n - target);
      if (best < 0 || miss < best || (miss == best && st > step)) best = miss, step = st;
    }
  std::vector<Tick> out;
  const double eps = 1e-9 * step;
  for (double k = std::ceil((lo - eps) / step);; k += 1) {
    const double v = k * step;
    if (v > hi + eps) break;
    if (labelsOn == Scale::Log && v <= 0) continue;
    out.push_back({v, formatTick(v, step)});
  }
  return out;
}

}  // namespace

std::string formatNumber(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return tidyExponent(b);
}

std::string formatTick(double v, double step) {
  if (std::fabs(v) < 1e-9 * std::fabs(step)) v = 0;  // not "-0.0" from rounding
  const double a = std::fabs(v);
  const double st = std::fabs(step);
  if (a == 0 && (st < 1e-4 || st >= 1e6)) return "0";  // neighbours in e-notation
  if (a > 0 && (a < 1e-4 || a >= 1e6)) {
    // Enough mantissa digits to tell neighbours apart: the step's digit position in v's decade.
    const int digits = std::max(1, int(std::floor(std::log10(a)) - std::floor(std::log10(st) + 1e-9)) + 1);
    return formatNumber(v, std::min(digits, 15));
  }
  const int decimals = std::max(0, int(std::ceil(-std::log10(st) - 1e-9)));
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", std::min(decimals, 15), v);
  return b;
}

std::vector<Tick> niceTicks(double lo, double hi, Scale scale, int target) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi)) throw UsageError("niceTicks: empty or non-finite range");
  if (scale == Scale::Linear) return linearTicks(lo, hi, target, Scale::Linear);
  if (!(lo > 0)) throw UsageError("niceTicks: a log axis needs lo > 0");
  const double llo = std::log10(lo), lhi = std::log10(hi), decades = lhi - llo;
  const double eps = 1e-9;
  // Multiples m x 10^e inside the range; `labelled` decides which of them carry a label.
  auto multiples = [&](auto labelled) {
    std::vector<Tick> out;
    for (int e = int(std::floor(llo)) - 1; e <= int(std::ceil(lhi)); ++e)
      for (int m = 1; m <= 9; ++m) {
        const double v = m * std::pow(10.0, e);
        if (v < lo * (1 - eps) || v > hi * (1 + eps)) continue;
        out.push_back({v, labelled(m, e) ? formatTick(v, std::pow(10.0, e)) : std::string()});
      }
    return out;
  };
  auto labelCount = [](const std::vector<Tick>& t) {
    int n = 0;
    for (const auto& x : t) n += !x.label.empty();
    return n;
  };
  if (decades >= 2) {
    // Every n-th decade labelled so that about `target` labels show.
    const int every = std::max(1, int(std::ceil(decades / std::max(1, target))));
    auto t = multiples([&](int m, int e) { return m == 1 && e % every == 0; });
    if (every > 1)  // minor ticks at 2..9 would crowd a wide axis: keep decades only
      t.erase(std::remove_if(t.begin(), t.end(), [](const Tick& x) {
                return std::fabs(x.value / std::pow(10.0, std::floor(std::log10(x.value) + 1e-12)) - 1) > 1e-9;
              }),
              t.end());
    return t;
  }
  auto t = multiples([](int m, int) { return m == 1 || m == 2 || m == 5; });
  if (labelCount(t) >= 2) return t;
  t = multiples([](int, int) { return true; });
  if (labelCount(t) >= 2) return t;
  return linearTicks(lo, hi, target, Scale::Log);
}

}  // namespace mscale::plot
