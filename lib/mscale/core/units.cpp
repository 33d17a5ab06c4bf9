#include "mscale/core/units.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "mscale/core/error.h"

namespace mscale {

uint64_t parseByteSize(const std::string& text, const std::string& what) {
  const char* s = text.c_str();
  char* end = nullptr;
  double v = std::strtod(s, &end);
  if (end == s || !std::isfinite(v) || v <= 0) throw UsageError(what + ": '" + text + "' is not a size (e.g. 512M, 1G)");
  std::string suffix(end);
  if (!suffix.empty() && (suffix.back() == 'B' || suffix.back() == 'b')) suffix.pop_back();
  double mult = 1;
  if (suffix.empty()) mult = 1;
  else if (suffix == "K" || suffix == "k") mult = 1024.0;
  else if (suffix == "M" || suffix == "m") mult = 1024.0 * 1024;
  else if (suffix == "G" || suffix == "g") mult = 1024.0 * 1024 * 1024;
  else if (suffix == "T" || suffix == "t") mult = 1024.0 * 1024 * 1024 * 1024;
  else throw UsageError(what + ": '" + text + "' has an unknown unit (use K, M, G or T)");
  // 2^64 bytes and more do not fit the count (and converting them would be undefined).
  if (!(v * mult < 18446744073709551616.0)) throw UsageError(what + ": '" + text + "' is larger than 16 EiB");
  return uint64_t(v * mult);
}

std::vector<double> parseDoubleList(const std::string& text, const std::string& what, size_t count) {
  std::vector<double> out;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t comma = text.find(',', pos);
    std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    char* end = nullptr;
    double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v))
      throw UsageError(what + ": '" + text + "' is not a comma-separated list of numbers");
    out.push_back(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (count && out.size() != count)
    throw UsageError(what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
  return out;
}

}  // namespace mscale
