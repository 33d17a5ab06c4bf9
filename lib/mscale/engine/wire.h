// Wire: the bytes the ranks of a distributed run send each other (summary, plan, spill index).
// Same binary, same machine word layout on every rank: values are copied as they are in memory.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace mscale::engine {

class WireWriter {
 public:
  template <class T>
  WireWriter& put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
    return *this;
  }
  WireWriter& put(const std::string& s) {
    put(uint64_t(s.size()));
    bytes_ += s;
    return *this;
  }
  template <class T>
  WireWriter& put(const std::vector<T>& v) {
    put(uint64_t(v.size()));
    for (const T& x : v) put(x);
    return *this;
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class WireReader {
 public:
  explicit WireReader(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof v);
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
  }
  void get(std::string& s) {
    uint64_t n;
    get(n);
    need(n);
    s.assign(bytes_, at_, size_t(n));
    at_ += size_t(n);
  }
  template <class T>
  void get(std::vector<T>& v) {
    uint64_t n;
    get(n);
    v.resize(size_t(n));
    for (T& x : v) get(x);
  }

 private:
  void need(uint64_t n) const {
    if (at_ + n > bytes_.size()) throw std::logic_error("engine: a message between ranks is shorter than its contents");
  }
  const std::string& bytes_;
  size_t at_ = 0;
};

}  // namespace mscale::engine
