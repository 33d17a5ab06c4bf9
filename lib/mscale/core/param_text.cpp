#include "mscale/core/param_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "mscale/core/error.h"

namespace mscale {

std::string exactNumber(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string shortestNumber(double v) {
  char b[40];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

long long wholeNumberIn(double v, long long lo, long long hi, const std::string& message) {
  if (!(v >= double(lo) && v <= double(hi)) || v != std::floor(v)) throw UsageError(message);
  return (long long)v;
}

}  // namespace mscale
