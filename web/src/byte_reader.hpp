#pragma once
// A stream of bytes, from an open file descriptor or from memory, with the line and column of
// every byte: the CSV and JSON readers of `cmasim view` locate their problems with it, and read
// files in 64 KiB blocks instead of whole (a page's inputs can be gigabytes).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cmasim::web {

class ByteReader {
 public:
  explicit ByteReader(std::string_view memory);  // not copied: must outlive the reader
  // `fd` is owned (closed by the destructor); at most `limit` bytes are read from it: a file that
  // grows past it while it is read ends there, with error() set.
  ByteReader(int fd, std::uint64_t limit);
  ~ByteReader();
  ByteReader(const ByteReader&) = delete;
  ByteReader& operator=(const ByteReader&) = delete;

  // The next byte (0..255) without consuming it, or -1 at the end (or after a read error).
  int peek() {
    if (at_ == end_ && !refill()) return -1;
    return static_cast<unsigned char>(*at_);
  }
  // Consumes the next byte (peek() first); keeps the line and column.
  void advance() {
    if (at_ == end_ && !refill()) return;
    if (*at_ == '\n') {
      ++line_;
      column_ = 0;
    } else {
      ++column_;
    }
    ++at_;
    ++offset_;
  }
  std::uint64_t offset() const { return offset_; }  // bytes consumed
  long line() const { return line_; }               // of the last byte consumed (1-based)
  long column() const { return column_; }           // of the last byte consumed (1-based; 0: none)
  const std::string& error() const { return error_; }  // a read error, "" if none

 private:
  bool refill();
  int fd_ = -1;
  std::vector<char> buffer_;
  const char* at_ = nullptr;
  const char* end_ = nullptr;
  std::uint64_t offset_ = 0, read_ = 0, limit_ = 0;
  long line_ = 1, column_ = 0;
  std::string error_;
};

}  // namespace cmasim::web
