#include "mscale/io/lzf.h"

#include <algorithm>
#include <cstring>

namespace mscale::io {

bool lzfDecompress(const unsigned char* in, size_t inSize, unsigned char* out, size_t outSize) {
  size_t ip = 0, op = 0;
  while (ip < inSize) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // literal run of ctrl + 1 bytes
      const size_t len = ctrl + 1;
      if (ip + len > inSize || op + len > outSize) return false;
      std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
    } else {  // back reference: length (ctrl >> 5) + 2, offset 13 bits + 1
      size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= inSize) return false;
        len += in[ip++];
      }
      if (ip >= inSize) return false;
      const size_t back = (size_t(ctrl & 0x1f) << 8) + in[ip++] + 1;
      len += 2;
      if (back > op || op + len > outSize) return false;
      for (size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];  // may overlap
    }
  }
  return op == outSize;
}

std::vector<unsigned char> lzfStoreLiterals(const unsigned char* data, size_t size) {
  std::vector<unsigned char> out;
  out.reserve(size + size / 32 + 1);
  for (size_t i = 0; i < size; i += 32) {
    const size_t n = std::min<size_t>(32, size - i);
    out.push_back(static_cast<unsigned char>(n - 1));
    out.insert(out.end(), data + i, data + i + n);
  }
  return out;
}

}  // namespace mscale::io
