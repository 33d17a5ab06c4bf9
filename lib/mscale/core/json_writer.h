// JsonWriter: a minimal streaming JSON writer for machine-readable outputs (info, sidecars).
#pragma once
#include <string>
#include <vector>

namespace mscale {

/// Builds one JSON value. Keys and values are appended in order; commas are automatic.
class JsonWriter {
 public:
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(const std::string& s);
  JsonWriter& value(const char* s) { return value(std::string(s)); }
  JsonWriter& value(double v);  // NaN and infinities become null
  JsonWriter& value(long long v);
  JsonWriter& value(unsigned long long v);
  JsonWriter& value(int v) { return value((long long)v); }
  JsonWriter& value(unsigned v) { return value((unsigned long long)v); }
  JsonWriter& value(long v) { return value((long long)v); }
  JsonWriter& value(unsigned long v) { return value((unsigned long long)v); }
  JsonWriter& value(bool b);
  JsonWriter& null();
  const std::string& str() const { return out_; }

 private:
  void separate();
  std::string out_;
  std::vector<bool> first_;
  bool afterKey_ = false;
};

std::string jsonEscape(const std::string& s);

}  // namespace mscale
