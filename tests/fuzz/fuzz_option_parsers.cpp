// The parsers of option values on arbitrary text. The first byte picks the parser:
//   0 --memory sizes ("512M")          1 lists (--gains, --levels)   2 three numbers (--viewpoint)
//   3 --roi sphere:/box: specs, resolved against a 4 x 4 x 4 grid of points
//   4 an ids:FILE region file (the text is the file)
//   5 --radii through the option table  6 --scale-min / --scale-max bounds ("2x")
// Oracle: a value, or mscale::Error (UsageError or InputError, exit 2).
#include <cstdint>
#include <string>
#include <vector>

#include "../../tools/command_line.h"
#include "fuzz_input.h"
#include "mscale/core/error.h"
#include "mscale/core/units.h"
#include "mscale/multiscale/analyze.h"
#include "mscale/multiscale/region.h"

using namespace mscale;

namespace {
const std::vector<double>& grid() {
  static const std::vector<double> xyz = [] {
    std::vector<double> v;
    for (int i = 0; i < 64; ++i) v.insert(v.end(), {double(i % 4), double(i / 4 % 4), double(i / 16)});
    return v;
  }();
  return xyz;
}

void resolve(const multiscale::Region& r) {
  const auto& xyz = grid();
  r.resolve(xyz.data(), xyz.size() / 3, /*distances=*/true, /*reach=*/1.5);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (data[0] % 7) {
      case 0: (void)parseByteSize(text, "--memory"); break;
      case 1: (void)parseDoubleList(text, "--gains"); break;
      case 2: (void)parseDoubleList(text, "--viewpoint", 3); break;
      case 3: resolve(multiscale::Region::parse(text)); break;
      case 4: resolve(multiscale::Region::parse("ids:" + fuzz::writeInput("region.ids", data + 1, size - 1))); break;
      case 5: {
        cli::CommandLine o("fuzz", "", "");
        o.value("radii", "R", "radii");
        std::string flag = "--radii", value = text;
        char* argv[] = {flag.data(), value.data(), nullptr};
        if (o.parse(2, argv)) (void)o.getPositiveList("radii");
        break;
      }
      case 6: (void)multiscale::ScaleBound::parse(text, "--scale-min"); break;
    }
  } catch (const Error&) {
  }
  return 0;
}
