// Every scan reader on arbitrary bytes: PLY (ascii, binary, tristrips), PCD (ascii, binary,
// LZF-compressed), LAS, XYZ, PTS, OBJ, OFF and scanalyze .conf. The first byte picks the
// format (the extension openScan dispatches on); the rest is the file.
//
// The oracle: a file is either read, points and faces, or refused with mscale::Error (exit 2
// in the CLI). Anything else is a finding: a crash, a sanitizer report, another exception
// (bad_alloc, length_error, out_of_range), a hang, or an allocation above -rss_limit_mb,
// which is what a header announcing 2^60 records must not cause.
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "mscale/core/error.h"
#include "mscale/io/scan_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string ext = mscale::fuzz::kScanExtensions[data[0] % mscale::fuzz::kScanFormats];
  const std::string path = mscale::fuzz::writeInput("input." + ext, data + 1, size - 1);
  try {
    auto reader = mscale::io::openScan(path);
    mscale::PointSet chunk;
    uint64_t points = 0;
    // An odd chunk size, so that records, LZF blocks and NaN runs straddle chunk ends.
    while (const size_t got = reader->read(chunk, 97)) points += got;
    mscale::io::validateFaces(path, reader->readFaces(), points);
  } catch (const mscale::Error&) {
  }
  return 0;
}
