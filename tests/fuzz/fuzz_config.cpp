// The TOML configuration (configs/<subcommand>.toml) on arbitrary text: parsed by toml++,
// then the table and its keys checked as every subcommand does. The first byte picks the
// table. Oracle: loaded, or refused with mscale::Error naming the file and line.
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "mscale/core/config.h"
#include "mscale/core/error.h"

namespace {
struct Table {
  const char* name;
  const char* known;
};
// The tables and keys of tools/cmd_normals.cpp, cmd_analyze.cpp and cmd_salient.cpp.
const Table kTables[] = {
    {"normals", "k,radius,max_radius,max_radius_spacings,orient_cell,recompute"},
    {"analyze", "scales,scale_min,scale_max,h_v,H_v,projection_tolerance,projection_max_iterations,"
                "projection_min_neighbours,keep_bits,k_max"},
    {"salient", "w_curvature,w_variance,w_size,size_radii,max_salient,min_gain,concave_factor,top_fraction,min_grade,"
                "threshold_ratio,max_extent_radii,spin_width,k_max,voxels_per_radius,view_resolution,render_resolution"},
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const Table& t = kTables[data[0] % (sizeof kTables / sizeof *kTables)];
  const std::string path = mscale::fuzz::writeInput("config.toml", data + 1, size - 1);
  try {
    const auto cfg = mscale::Config::load(path, t.name, t.known);
    const std::string known = t.known;
    for (size_t a = 0; a < known.size();) {
      size_t b = known.find(',', a);
      if (b == std::string::npos) b = known.size();
      const std::string key = known.substr(a, b - a);
      // Each accessor either gives the value or refuses a value of another type.
      for (int kind = 0; kind < 3; ++kind) {
        try {
          if (kind == 0) (void)cfg.number(key);
          if (kind == 1) (void)cfg.boolean(key);
          if (kind == 2) (void)cfg.text(key);
        } catch (const mscale::Error&) {
        }
      }
      a = b + 1;
    }
  } catch (const mscale::Error&) {
  }
  return 0;
}
