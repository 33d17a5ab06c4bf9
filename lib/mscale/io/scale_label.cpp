#include "mscale/io/scale_label.h"

#include <cstdio>

namespace mscale::io {

namespace {
std::string fmt(const char* format, double v) {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}
}  // namespace

ScaleLabel scaleLabel(const StoreReader& r, const std::string& dataset, uint64_t index) {
  const std::string of = std::to_string(index);
  if (dataset.rfind("/curvature/", 0) == 0 && r.has("/curvature/radii")) {
    const auto radii = r.readDouble("/curvature/radii");
    if (index < radii.size()) {
      const double abs = radii[index];
      const bool unitBox = r.hasAttribute("/curvature/radii", "given_in") &&
                           r.stringAttribute("/curvature/radii", "given_in") == "unit box" &&
                           r.hasAttribute("/curvature/radii", "unit_box_scale");
      const double given = unitBox ? abs / r.doubleAttribute("/curvature/radii", "unit_box_scale") : abs;
      const std::string count = "radius index " + of + " of " + std::to_string(radii.size());
      return {"_r" + fmt("%.4g", given),
              unitBox ? "at radius " + fmt("%.9g", given) + " (unit box; " + fmt("%.9g", abs) + " input units), " + count
                      : "at radius " + fmt("%.9g", abs) + " (input units), " + count};
    }
  }
  const char* scales = dataset == "/igss/curvature" ? "/igss/t" : "/scales/t";
  if (r.has(scales)) {
    const auto t = r.readDouble(scales);
    if (index < t.size()) {
      const std::string where = dataset == "/igss/curvature"
                                    ? "at flow time t = " + fmt("%.17g", t[index]) + ", saved step " + of + " of " +
                                          std::to_string(t.size())
                                    : "at t = " + fmt("%.17g", t[index]) + ", scale index " + of + " of " +
                                          std::to_string(t.size()) + " (0 = coarsest)";
      return {"_t" + fmt("%.4g", t[index]), where};
    }
  }
  return {"_l" + of, "column " + of};
}

}  // namespace mscale::io
