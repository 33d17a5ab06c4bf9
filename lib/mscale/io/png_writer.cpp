#include "mscale/io/png_writer.h"

#include <zlib.h>

#include <cstdio>

#include "mscale/core/error.h"
#include "mscale/io/scan_writer.h"

namespace mscale::io {

namespace {
void put32(std::vector<uint8_t>& o, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) o.push_back(uint8_t(v >> s));
}
/// One PNG chunk: length, type, data, CRC-32 of type and data (PNG spec §5.3).
void chunk(std::vector<uint8_t>& o, const char* type, const std::vector<uint8_t>& data) {
  put32(o, uint32_t(data.size()));
  const size_t at = o.size();
  o.insert(o.end(), type, type + 4);
  o.insert(o.end(), data.begin(), data.end());
  put32(o, uint32_t(crc32(0L, o.data() + at, uInt(o.size() - at))));
}
}  // namespace

void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != size_t(width) * size_t(height) * 3)
    throw IoError(path, "writePng: the image is not width x height x 3");
  // Filter type 0 (none) before every scanline.
  std::vector<uint8_t> raw;
  raw.reserve(size_t(height) * (size_t(width) * 3 + 1));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + long(size_t(y) * size_t(width) * 3),
               rgb.begin() + long(size_t(y + 1) * size_t(width) * 3));
  }
  uLongf len = compressBound(uLong(raw.size()));
  std::vector<uint8_t> z(len);
  if (compress2(z.data(), &len, raw.data(), uLong(raw.size()), 6) != Z_OK) throw IoError(path, "compression failed");
  z.resize(len);
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> ihdr;
  put32(ihdr, uint32_t(width));
  put32(ihdr, uint32_t(height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, no filter choice, no interlace
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", {});
  AtomicFile out(path);
  FILE* f = std::fopen(out.tempPath().c_str(), "wb");
  if (!f || std::fwrite(png.data(), 1, png.size(), f) != png.size() || std::fclose(f) != 0)
    throw IoError(path, "cannot write the PNG");
  out.commit();
}

}  // namespace mscale::io
