// LZF (Marc Lehmann's format, as used by PCD binary_compressed): decompression, and a
// literal-only compressor that writes valid LZF streams for tests and writers.
#pragma once
#include <cstddef>
#include <vector>

namespace mscale::io {

/// Decompresses exactly `outSize` bytes; false on any malformed or short stream.
bool lzfDecompress(const unsigned char* in, size_t inSize, unsigned char* out, size_t outSize);
/// A valid LZF stream of `data` made of literal runs only (no back references).
std::vector<unsigned char> lzfStoreLiterals(const unsigned char* data, size_t size);

}  // namespace mscale::io
