// A minimal PNG writer (8-bit RGB, zlib-compressed) for figures.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace mscale::io {

/// Writes width x height RGB pixels (row-major, 3 bytes each) as a PNG, under a temporary
/// name renamed when complete. Throws IoError.
void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);

}  // namespace mscale::io
