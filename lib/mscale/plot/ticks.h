// Axis ticks for figures: "nice" steps of 1, 2 or 5 x 10^k on linear axes, decades and their
// 2 and 5 multiples on log axes (Heckbert, "Nice numbers for graph labels", Graphics Gems 1990).
#pragma once
#include <string>
#include <vector>

namespace mscale::plot {

enum class Scale { Linear, Log };

struct Tick {
  double value;
  std::string label;  // empty for a minor tick
};

/// Ticks inside [lo, hi] (lo < hi; both > 0 on a log axis), about `target` of them labelled.
/// Linear: multiples of the step of 1, 2 or 5 x 10^k that gives the count nearest `target`. Log: labelled decades with minor ticks at 2..9 x 10^k
/// when the axis spans two decades or more; below, 1, 2, 5 x 10^k labelled (then every integer
/// multiple) so that at least two labels show; an axis narrower than that falls back to linear
/// steps. Throws UsageError for an empty or non-finite range.
std::vector<Tick> niceTicks(double lo, double hi, Scale scale, int target = 6);

/// A tick label: fixed notation with no trailing zeros for 1e-4 <= |v| < 1e6 ("0.02", "150"),
/// otherwise "2e-05" style written as "2e-5"; `step` (the tick spacing) sets the decimals so that
/// neighbours differ. Zero is "0".
std::string formatTick(double v, double step);

/// A number with `digits` significant digits for captions and labels ("0.0363", "1.2e+04" as
/// "1.2e4"), no trailing zeros.
std::string formatNumber(double v, int digits = 3);

}  // namespace mscale::plot
