#include "mscale/core/json_writer.h"

#include <cmath>
#include <cstdio>

namespace mscale {

std::string jsonEscape(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += char(c);
        }
    }
  }
  return o + "\"";
}

void JsonWriter::separate() {
  if (afterKey_) {
    afterKey_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) out_ += ", ";
    first_.back() = false;
  }
}

JsonWriter& JsonWriter::beginObject() { separate(); out_ += "{"; first_.push_back(true); return *this; }
JsonWriter& JsonWriter::endObject() { out_ += "}"; first_.pop_back(); return *this; }
JsonWriter& JsonWriter::beginArray() { separate(); out_ += "["; first_.push_back(true); return *this; }
JsonWriter& JsonWriter::endArray() { out_ += "]"; first_.pop_back(); return *this; }
JsonWriter& JsonWriter::key(const std::string& k) {
  separate();
  out_ += jsonEscape(k) + ": ";
  afterKey_ = true;
  return *this;
}
JsonWriter& JsonWriter::value(const std::string& s) { separate(); out_ += jsonEscape(s); return *this; }
JsonWriter& JsonWriter::value(double v) {
  separate();
  if (!std::isfinite(v)) { out_ += "null"; return *this; }
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  out_ += b;
  return *this;
}
JsonWriter& JsonWriter::value(long long v) { separate(); out_ += std::to_string(v); return *this; }
JsonWriter& JsonWriter::value(unsigned long long v) { separate(); out_ += std::to_string(v); return *this; }
JsonWriter& JsonWriter::value(bool b) { separate(); out_ += b ? "true" : "false"; return *this; }
JsonWriter& JsonWriter::null() { separate(); out_ += "null"; return *this; }

}  // namespace mscale
