// ScalarType: the binary scalar types of PLY, PCD and LAS, with sizes and names.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace mscale {

enum class ScalarType : uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

size_t scalarSize(ScalarType t);
/// PLY's name for the type ("uchar", "float", ...).
const char* plyTypeName(ScalarType t);
/// numpy's name for the type ("uint16", "float32"): HDF5 attribute descriptions and Python.
const char* numpyTypeName(ScalarType t);
/// Parses a PLY type name, both spellings ("uchar"/"uint8", "float"/"float32"); false if unknown.
bool parsePlyType(const std::string& name, ScalarType& out);

/// Reads one scalar of type t from p (host byte order after `swap`) as double.
inline double loadScalar(const unsigned char* p, ScalarType t, bool swap) {
  unsigned char b[8];
  if (swap) {
    const size_t n = scalarSize(t);
    for (size_t i = 0; i < n; ++i) b[i] = p[n - 1 - i];
    p = b;
  }
  // Fixed-size copies, which compile to single loads (a copy of scalarSize(t) bytes was a
  // call to memcpy per field).
  switch (t) {
    case ScalarType::Int8: { int8_t v; std::memcpy(&v, p, 1); return v; }
    case ScalarType::UInt8: return p[0];
    case ScalarType::Int16: { int16_t v; std::memcpy(&v, p, 2); return v; }
    case ScalarType::UInt16: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    case ScalarType::Int32: { int32_t v; std::memcpy(&v, p, 4); return v; }
    case ScalarType::UInt32: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    case ScalarType::Int64: { int64_t v; std::memcpy(&v, p, 8); return double(v); }
    case ScalarType::UInt64: { uint64_t v; std::memcpy(&v, p, 8); return double(v); }
    case ScalarType::Float32: { float v; std::memcpy(&v, p, 4); return v; }
    case ScalarType::Float64: { double v; std::memcpy(&v, p, 8); return v; }
  }
  return 0;
}

/// Writes v as type t (little endian host) to p; integer types are rounded and clamped.
void storeScalar(unsigned char* p, ScalarType t, double v);

}  // namespace mscale
