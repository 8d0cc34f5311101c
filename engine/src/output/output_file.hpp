#pragma once
// OutputFile: a buffered, append-only output stream for results that must survive interruption.
// Rows go to `<path>.partial` and are flushed as the run goes; commit() renames the file to
// `<path>` only when the run ended normally, so a truncated file never looks complete.
// Optionally keeps a SHA-256 of every byte written.
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace cmasim {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t size);
  std::string hex_digest();  // finishes the hash; call once

 private:
  struct Ctx;
  std::unique_ptr<Ctx> ctx_;
};

class OutputFile {
 public:
  // Opens `<path>.partial` for writing (truncating). Throws std::runtime_error on failure.
  OutputFile(std::string path, bool hash);
  ~OutputFile();  // flushes; leaves the .partial file if commit() was not called
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Appends text to the buffer; writes the buffer out once it is large.
  void append(std::string_view text) {
    buffer_.insert(buffer_.end(), text.begin(), text.end());
    if (buffer_.size() >= kFlushBytes) flush();
  }
  // The buffer's tail, for writing numbers in place: reserve `n` bytes, then commit `used`.
  char* reserve(std::size_t n) {
    pending_ = buffer_.size();
    buffer_.resize(pending_ + n);
    return buffer_.data() + pending_;
  }
  void commit_reserved(std::size_t used) { buffer_.resize(pending_ + used); }
  // Ends a row: flushes if the buffer is large.
  void end_row() {
    buffer_.push_back('\n');
    if (buffer_.size() >= kFlushBytes) flush();
  }

  void flush();  // writes every complete buffered byte to the file
  // Flushes and renames `<path>.partial` to `<path>`.
  void commit();
  std::string sha256_hex();  // only if constructed with hash = true; call after the last write
  const std::string& path() const { return path_; }

 private:
  static constexpr std::size_t kFlushBytes = 1 << 16;
  std::string path_;
  std::string partial_path_;
  int fd_ = -1;
  std::vector<char> buffer_;
  std::size_t pending_ = 0;
  std::unique_ptr<Sha256> sha_;
  bool committed_ = false;
};

// Writes `text` to `path` atomically: a temporary file in the same directory, fsync, rename.
void write_file_atomically(const std::string& path, std::string_view text);

}  // namespace cmasim
