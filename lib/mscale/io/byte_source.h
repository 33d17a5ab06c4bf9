// ByteSource: buffered sequential reading of a file, with a text tokenizer on top for the
// ASCII formats. Both report the byte offset or line number for error messages.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace mscale::io {

class ByteSource {
 public:
  /// Opens `path`; throws InputError (exit 2) if it is missing or not a regular file.
  explicit ByteSource(const std::string& path);
  ~ByteSource();
  ByteSource(const ByteSource&) = delete;
  ByteSource& operator=(const ByteSource&) = delete;

  const std::string& path() const { return path_; }
  uint64_t fileSize() const { return size_; }
  uint64_t offset() const { return offset_; }
  /// Copies n bytes; false when the file ends first (nothing is consumed then).
  bool read(void* dst, size_t n);
  /// Pointer to the next n bytes inside the buffer (valid until the next call), or nullptr at EOF.
  const unsigned char* peek(size_t n);
  void skip(size_t n);
  bool skipBytes(uint64_t n);
  /// One line without its terminator ("\n", "\r\n" or "\r"); false at end of file.
  bool readLine(std::string& line);
  bool atEnd();
  /// Bytes left after the offset, except one final line ending ("\n" or "\r\n") that writers
  /// put after a binary body: what the binary readers refuse as data past the announced records.
  uint64_t bytesPastBody();
  void seek(uint64_t offset);

 private:
  bool fill(size_t need);
  std::string path_;
  FILE* file_ = nullptr;
  uint64_t size_ = 0, offset_ = 0;
  std::vector<unsigned char> buf_;
  size_t pos_ = 0, len_ = 0;
};

/// Whitespace-separated tokens of an ASCII body, with the current line number.
class TokenReader {
 public:
  explicit TokenReader(ByteSource& src) : src_(src) {}
  /// Next token, crossing line ends; false at end of file.
  bool next(std::string_view& tok);
  /// Next token on the current line only; false at the end of the line.
  bool nextOnLine(std::string_view& tok);
  /// Drops the rest of the current line.
  void endLine();
  uint64_t line() const { return line_; }
  void setLine(uint64_t l) { line_ = l; }

 private:
  bool loadLine();
  ByteSource& src_;
  std::string cur_;
  size_t pos_ = 0;
  bool have_ = false;
  uint64_t line_ = 0;
};

/// Strict number parsing: the whole token must be a number. False otherwise.
bool parseDouble(std::string_view tok, double& v);
bool parseInt64(std::string_view tok, int64_t& v);

}  // namespace mscale::io
