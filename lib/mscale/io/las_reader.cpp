// LAS reader: versions 1.0 to 1.4, point formats 0 to 10, uncompressed. Coordinates are
// X * scale + offset in double; intensity, returns, classification, gps_time and rgb are kept.
#include <cmath>
#include <cstring>

#include "mscale/core/error.h"
#include "mscale/io/byte_source.h"
#include "mscale/io/format_readers.h"

namespace mscale::io {
namespace {

template <class T>
T get(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // LAS is little endian; so is every host mscale targets
  return v;
}

// Core record sizes of point formats 0..10 (ASPRS LAS 1.4 R15, table 7 onwards).
constexpr uint16_t kFormatSize[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};

class LasReader final : public ScanReader {
 public:
  explicit LasReader(const std::string& path) : ScanReader(path), src_(path) { parseHeader(); }

  size_t readRecords(PointSet& chunk, size_t maxRecords) override {
    if (done_ >= header_.records) return 0;
    const size_t n = size_t(std::min<uint64_t>(maxRecords, header_.records - done_));
    const size_t base = chunk.size();
    chunk.positions.resize(3 * (base + n));
    for (auto& a : chunk.attributes) a.values.resize(base + n);
    for (size_t r = 0; r < n; ++r) {
      const unsigned char* p = src_.peek(recordLength_);
      if (!p)
        throw InputError(path_, "truncated: point record " + std::to_string(done_ + r) + " of " +
                                    std::to_string(header_.records));
      decode(p, chunk, base + r);
      src_.skip(recordLength_);
    }
    done_ += n;
    recordIndex_ += n;
    return n;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_, what); }

  /// The rule of the PLY reader: the body ends where the header says, here at the end of the
  /// last point record, unless the header announces what follows: LAS 1.3 waveform data or
  /// LAS 1.4 extended VLRs starting there. Anything else (a count that is too small, appended
  /// data, which reading on would drop) is refused with the count, checked before any point.
  void checkNothingAfterPoints(const unsigned char* h, size_t avail, int minor, uint16_t headerSize, uint64_t end,
                               uint64_t count) const {
    const uint64_t size = src_.fileSize();
    if (size <= end) return;
    const uint64_t waveform = minor >= 3 && headerSize >= 235 && avail >= 235 ? get<uint64_t>(h + 227) : 0;
    const uint64_t evlr = minor >= 4 && headerSize >= 375 && avail >= 247 ? get<uint64_t>(h + 235) : 0;
    const uint32_t evlrs = minor >= 4 && headerSize >= 375 && avail >= 247 ? get<uint32_t>(h + 243) : 0;
    if (waveform == end || (evlrs > 0 && evlr == end)) return;
    fail(std::to_string(size - end) + " bytes after the last point record (the header announces " + std::to_string(count) +
         " points of " + std::to_string(recordLength_) + " bytes, and no waveform data or extended VLRs after them): a count "
         "is wrong or data was appended");
  }

  void parseHeader() {
    unsigned char h[375] = {0};
    const size_t avail = size_t(std::min<uint64_t>(src_.fileSize(), sizeof(h)));
    if (avail < 227 || !src_.read(h, avail)) fail("not a LAS file (shorter than a LAS header)");
    if (std::memcmp(h, "LASF", 4) != 0) fail("not a LAS file (no LASF signature)");
    const int major = h[24], minor = h[25];
    if (major != 1 || minor > 4) fail("unsupported LAS version " + std::to_string(major) + "." + std::to_string(minor));
    const uint16_t headerSize = get<uint16_t>(h + 94);
    const uint32_t dataOffset = get<uint32_t>(h + 96);
    const uint8_t rawFormat = h[104];
    recordLength_ = get<uint16_t>(h + 105);
    uint64_t count = get<uint32_t>(h + 107);
    if (rawFormat & 0xC0)
      fail("this LAS file is LAZ-compressed (point format bits 6/7 set); decompress it first, e.g. "
           "'laszip -i in.laz -o out.las' or 'pdal translate in.laz out.las'");
    format_ = rawFormat;
    if (format_ > 10) fail("unsupported LAS point format " + std::to_string(format_));
    if (format_ > 5 && minor < 4) fail("point format " + std::to_string(format_) + " requires LAS 1.4");
    if (minor >= 4 && headerSize >= 375 && avail >= 255) {
      const uint64_t ext = get<uint64_t>(h + 247);
      if (count == 0 || ext != 0) count = ext;
    }
    if (recordLength_ < kFormatSize[format_])
      fail("point record length " + std::to_string(recordLength_) + " is shorter than point format " +
           std::to_string(format_) + " needs (" + std::to_string(kFormatSize[format_]) + ")");
    if (headerSize < 227 || dataOffset < headerSize) fail("corrupt LAS header (header size or point data offset)");
    for (int k = 0; k < 3; ++k) {
      scale_[k] = get<double>(h + 131 + 8 * k);
      offset_[k] = get<double>(h + 155 + 8 * k);
      if (!(scale_[k] != 0) || !std::isfinite(scale_[k]) || !std::isfinite(offset_[k]))
        fail("corrupt LAS header: scale or offset is zero or not finite");
    }
    // Divided, not multiplied: a LAS 1.4 count of 2^49 times 32768 bytes wraps to 0.
    if (dataOffset > src_.fileSize() || (recordLength_ > 0 && count > (src_.fileSize() - dataOffset) / recordLength_))
      fail("truncated: the header announces " + std::to_string(count) + " points of " + std::to_string(recordLength_) +
           " bytes after offset " + std::to_string(dataOffset) + ", the file has " + std::to_string(src_.fileSize()) +
           " bytes");
    checkNothingAfterPoints(h, avail, minor, headerSize, dataOffset + uint64_t(recordLength_) * count, count);
    header_.format = "las";
    header_.variant = std::to_string(major) + "." + std::to_string(minor) + " point format " + std::to_string(format_);
    header_.records = count;
    const bool legacy = format_ <= 5;
    hasGps_ = format_ == 1 || format_ >= 3;
    hasRgb_ = format_ == 2 || format_ == 3 || format_ == 5 || format_ == 7 || format_ == 8 || format_ == 10;
    hasNir_ = format_ == 8 || format_ == 10;
    header_.attributes = {{"intensity", ScalarType::UInt16},
                          {"return_number", ScalarType::UInt8},
                          {"number_of_returns", ScalarType::UInt8},
                          {"classification", ScalarType::UInt8},
                          {"point_source_id", ScalarType::UInt16}};
    if (hasGps_) header_.attributes.emplace_back("gps_time", ScalarType::Float64);
    if (hasRgb_) {
      header_.attributes.emplace_back("red", ScalarType::UInt16);
      header_.attributes.emplace_back("green", ScalarType::UInt16);
      header_.attributes.emplace_back("blue", ScalarType::UInt16);
    }
    if (hasNir_) header_.attributes.emplace_back("nir", ScalarType::UInt16);
    (void)legacy;
    dataOffset_ = dataOffset;
    src_.seek(dataOffset);
  }

  bool seekRecord(uint64_t record) override {
    src_.seek(dataOffset_ + record * recordLength_);
    done_ = recordIndex_ = record;
    return true;
  }

  void decode(const unsigned char* p, PointSet& c, size_t i) {
    for (int k = 0; k < 3; ++k) c.positions[3 * i + size_t(k)] = double(get<int32_t>(p + 4 * k)) * scale_[k] + offset_[k];
    auto& a = c.attributes;
    a[0].values[i] = get<uint16_t>(p + 12);
    size_t rgbAt, gpsAt;
    if (format_ <= 5) {
      a[1].values[i] = p[14] & 0x07;
      a[2].values[i] = (p[14] >> 3) & 0x07;
      a[3].values[i] = p[15] & 0x1f;  // bits 5-7 are flags
      a[4].values[i] = get<uint16_t>(p + 18);
      gpsAt = 20;
      rgbAt = format_ == 2 ? 20 : 28;
    } else {
      a[1].values[i] = p[14] & 0x0f;
      a[2].values[i] = (p[14] >> 4) & 0x0f;
      a[3].values[i] = p[16];
      a[4].values[i] = get<uint16_t>(p + 20);
      gpsAt = 22;
      rgbAt = 30;
    }
    size_t slot = 5;
    if (hasGps_) a[slot++].values[i] = get<double>(p + gpsAt);
    if (hasRgb_)
      for (int k = 0; k < 3; ++k) a[slot++].values[i] = get<uint16_t>(p + rgbAt + 2 * size_t(k));
    if (hasNir_) a[slot++].values[i] = get<uint16_t>(p + rgbAt + 6);
  }

  ByteSource src_;
  uint8_t format_ = 0;
  uint16_t recordLength_ = 0;
  double scale_[3], offset_[3];
  bool hasGps_ = false, hasRgb_ = false, hasNir_ = false;
  uint64_t done_ = 0;
  uint64_t dataOffset_ = 0;  // the first point record
};

}  // namespace

std::unique_ptr<ScanReader> openLas(const std::string& path) { return std::make_unique<LasReader>(path); }

}  // namespace mscale::io
