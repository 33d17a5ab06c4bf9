// Helpers of the typed stage parameters (fit/normal_params.h, multiscale/analyze_params.h, ...):
// numbers echoed exactly into TOML and signatures, whole numbers checked where they are read.
#pragma once
#include <string>

namespace mscale {

/// `v` with 17 significant digits ("%.17g"): read back, it is the same double.
std::string exactNumber(double v);
/// The shortest text that reads back to `v` ("0.01", "1e-09"): for defaults shown in --help.
std::string shortestNumber(double v);
/// `v` as a whole number in [lo, hi]; UsageError(message) otherwise (a fraction, NaN, out of range).
long long wholeNumberIn(double v, long long lo, long long hi, const std::string& message);

}  // namespace mscale
