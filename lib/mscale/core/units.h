// Parsing of sizes ("512M", "1G") and of small numeric lists given on the command line.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace mscale {

/// "1G", "512M", "64k", "1000000" (bytes; K/M/G/T powers of 1024, optional trailing B).
/// Throws UsageError naming `what` when the text is not a size.
uint64_t parseByteSize(const std::string& text, const std::string& what);
/// "1.5,2,-3" into doubles; throws UsageError naming `what` unless exactly `count` values
/// (count 0 = any number of at least one).
std::vector<double> parseDoubleList(const std::string& text, const std::string& what, size_t count = 0);

}  // namespace mscale
