// How a column of a multi-scale dataset is named when exported: by the scale's value (k1_r0.03,
// beta_t0.0123), not its index, since t and r are what a user chose and reads (DESIGN §4 layout).
#pragma once
#include <cstdint>
#include <string>

#include "mscale/io/hdf5_store.h"

namespace mscale::io {

struct ScaleLabel {
  std::string suffix;  // "_r0.03", "_t0.0123"; "_l5" for a dataset with no known scale list
  std::string where;   // "at radius 0.03 (unit box; 0.0023 input units), radius index 0 of 2"
};

/// Column `index` of `dataset`: /curvature/* by /curvature/radii (as the user gave them: unit
/// box or input units), /igss/curvature by /igss/t, every other N x L dataset by /scales/t.
ScaleLabel scaleLabel(const StoreReader& r, const std::string& dataset, uint64_t index);

}  // namespace mscale::io
