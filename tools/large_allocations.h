// For the subcommands whose column solids allocate and free ~100 MB buffers per radius and axis
// (curvature, salient).
#pragma once

namespace mscale::cli {

/// Keeps glibc from unmapping and mapping each large buffer again (page faults were 15% of the
/// time on igea at r = 0.03).
void keepLargeAllocations();

}  // namespace mscale::cli
