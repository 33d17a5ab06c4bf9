#include "mscale/io/byte_source.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cctype>
#include <cstring>

#include "mscale/core/error.h"

namespace mscale::io {

namespace {
constexpr size_t kBufferSize = 1 << 20;
}

ByteSource::ByteSource(const std::string& path) : path_(path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputError(path, "not a regular file");
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  size_ = uint64_t(st.st_size);
  // No more than the file: opening a small file must not clear a megabyte (the fuzz targets
  // open thousands per second; .conf lists and OBJ/OFF probes open files twice).
  buf_.resize(size_t(std::min<uint64_t>(kBufferSize, size_ + 1)));
}

ByteSource::~ByteSource() {
  if (file_) std::fclose(file_);
}

bool ByteSource::fill(size_t need) {
  if (len_ - pos_ >= need) return true;
  if (need > buf_.size()) buf_.resize(need);
  std::memmove(buf_.data(), buf_.data() + pos_, len_ - pos_);
  len_ -= pos_;
  pos_ = 0;
  while (len_ < need) {
    size_t got = std::fread(buf_.data() + len_, 1, buf_.size() - len_, file_);
    if (got == 0) {
      if (std::ferror(file_)) throw IoError(path_, std::string("read error: ") + std::strerror(errno));
      return false;
    }
    len_ += got;
  }
  return true;
}

uint64_t ByteSource::bytesPastBody() {
  const uint64_t extra = size_ - offset_;
  const unsigned char* p = extra <= 2 && extra > 0 ? peek(size_t(extra)) : nullptr;
  const bool lineEnd = p && ((extra == 1 && p[0] == '\n') || (extra == 2 && p[0] == '\r' && p[1] == '\n'));
  return lineEnd ? 0 : extra;
}

bool ByteSource::read(void* dst, size_t n) {
  if (!fill(n)) return false;
  std::memcpy(dst, buf_.data() + pos_, n);
  pos_ += n;
  offset_ += n;
  return true;
}

const unsigned char* ByteSource::peek(size_t n) {
  if (!fill(n)) return nullptr;
  return buf_.data() + pos_;
}

void ByteSource::skip(size_t n) {
  pos_ += n;
  offset_ += n;
}

bool ByteSource::skipBytes(uint64_t n) {
  if (offset_ + n > size_) return false;
  seek(offset_ + n);
  return true;
}

void ByteSource::seek(uint64_t offset) {
  uint64_t bufStart = offset_ - pos_;
  if (offset >= bufStart && offset <= bufStart + len_) {
    pos_ = size_t(offset - bufStart);
    offset_ = offset;
    return;
  }
  if (std::fseek(file_, long(offset), SEEK_SET) != 0) throw IoError(path_, "seek failed");
  pos_ = len_ = 0;
  offset_ = offset;
}

bool ByteSource::atEnd() { return !fill(1); }

bool ByteSource::readLine(std::string& line) {
  line.clear();
  if (!fill(1)) return false;
  for (;;) {
    if (pos_ == len_ && !fill(1)) return true;
    const unsigned char* start = buf_.data() + pos_;
    const size_t avail = len_ - pos_;
    const void* nl = std::memchr(start, '\n', avail);
    const size_t n = nl ? size_t(static_cast<const unsigned char*>(nl) - start) : avail;
    line.append(reinterpret_cast<const char*>(start), n);
    pos_ += n;
    offset_ += n;
    if (nl) {
      pos_ += 1;
      offset_ += 1;
      break;
    }
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

bool TokenReader::loadLine() {
  if (!src_.readLine(cur_)) return false;
  ++line_;
  pos_ = 0;
  have_ = true;
  return true;
}

bool TokenReader::nextOnLine(std::string_view& tok) {
  if (!have_) return false;
  while (pos_ < cur_.size() && std::isspace(static_cast<unsigned char>(cur_[pos_]))) ++pos_;
  if (pos_ >= cur_.size()) return false;
  size_t b = pos_;
  while (pos_ < cur_.size() && !std::isspace(static_cast<unsigned char>(cur_[pos_]))) ++pos_;
  tok = std::string_view(cur_).substr(b, pos_ - b);
  return true;
}

bool TokenReader::next(std::string_view& tok) {
  for (;;) {
    if (nextOnLine(tok)) return true;
    if (!loadLine()) return false;
  }
}

void TokenReader::endLine() {
  have_ = false;
  cur_.clear();
}

bool parseDouble(std::string_view tok, double& v) {
  if (tok.empty()) return false;
  // from_chars for double is in libstdc++ 11+; it rejects "nan"/"inf" spellings differently, so
  // handle those first: NaN is data (dropped later), inf is caught by the caller.
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (*b == '+') ++b;
  auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc() && r.ptr == e) return true;
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) {
    v = std::strtod(std::string(tok).c_str(), nullptr);
    return true;
  }
  return false;
}

bool parseInt64(std::string_view tok, int64_t& v) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

}  // namespace mscale::io
