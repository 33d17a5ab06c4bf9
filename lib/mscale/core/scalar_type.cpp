#include "mscale/core/scalar_type.h"

#include <cmath>
#include <limits>

namespace mscale {

size_t scalarSize(ScalarType t) {
  switch (t) {
    case ScalarType::Int8: case ScalarType::UInt8: return 1;
    case ScalarType::Int16: case ScalarType::UInt16: return 2;
    case ScalarType::Int32: case ScalarType::UInt32: case ScalarType::Float32: return 4;
    case ScalarType::Int64: case ScalarType::UInt64: case ScalarType::Float64: return 8;
  }
  return 0;
}

const char* plyTypeName(ScalarType t) {
  switch (t) {
    case ScalarType::Int8: return "char";
    case ScalarType::UInt8: return "uchar";
    case ScalarType::Int16: return "short";
    case ScalarType::UInt16: return "ushort";
    case ScalarType::Int32: return "int";
    case ScalarType::UInt32: return "uint";
    case ScalarType::Int64: return "int64";
    case ScalarType::UInt64: return "uint64";
    case ScalarType::Float32: return "float";
    case ScalarType::Float64: return "double";
  }
  return "?";
}

bool parsePlyType(const std::string& n, ScalarType& out) {
  struct Entry { const char* a; const char* b; ScalarType t; };
  static const Entry table[] = {
      {"char", "int8", ScalarType::Int8},       {"uchar", "uint8", ScalarType::UInt8},
      {"short", "int16", ScalarType::Int16},    {"ushort", "uint16", ScalarType::UInt16},
      {"int", "int32", ScalarType::Int32},      {"uint", "uint32", ScalarType::UInt32},
      {"float", "float32", ScalarType::Float32}, {"double", "float64", ScalarType::Float64},
  };
  for (const auto& e : table)
    if (n == e.a || n == e.b) { out = e.t; return true; }
  return false;
}

template <class T>
static void storeInt(unsigned char* p, double v) {
  double r = std::nearbyint(v);
  if (!(r >= double(std::numeric_limits<T>::lowest()))) r = double(std::numeric_limits<T>::lowest());
  if (r > double(std::numeric_limits<T>::max())) r = double(std::numeric_limits<T>::max());
  T x = static_cast<T>(r);
  std::memcpy(p, &x, sizeof(T));
}

void storeScalar(unsigned char* p, ScalarType t, double v) {
  switch (t) {
    case ScalarType::Int8: storeInt<int8_t>(p, v); break;
    case ScalarType::UInt8: storeInt<uint8_t>(p, v); break;
    case ScalarType::Int16: storeInt<int16_t>(p, v); break;
    case ScalarType::UInt16: storeInt<uint16_t>(p, v); break;
    case ScalarType::Int32: storeInt<int32_t>(p, v); break;
    case ScalarType::UInt32: storeInt<uint32_t>(p, v); break;
    case ScalarType::Int64: storeInt<int64_t>(p, v); break;
    case ScalarType::UInt64: storeInt<uint64_t>(p, v); break;
    case ScalarType::Float32: { float f = float(v); std::memcpy(p, &f, 4); break; }
    case ScalarType::Float64: std::memcpy(p, &v, 8); break;
  }
}

const char* numpyTypeName(ScalarType t) {
  switch (t) {
    case ScalarType::Int8: return "int8";
    case ScalarType::UInt8: return "uint8";
    case ScalarType::Int16: return "int16";
    case ScalarType::UInt16: return "uint16";
    case ScalarType::Int32: return "int32";
    case ScalarType::UInt32: return "uint32";
    case ScalarType::Int64: return "int64";
    case ScalarType::UInt64: return "uint64";
    case ScalarType::Float32: return "float32";
    case ScalarType::Float64: return "float64";
  }
  return "?";
}

}  // namespace mscale
