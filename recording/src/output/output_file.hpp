#pragma once
// OutputFile: a buffered, append-only output stream for results that must survive interruption.
// Rows go to `<path>.partial` and are flushed as the run goes; commit() renames the file to
// `<path>` only when the run ended normally, so a truncated file never looks complete.
// Optionally keeps a SHA-256 of every byte written.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

#include "cmasim/outdir/output_dir.hpp"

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
  // Creates `<name>.partial` in `dir` (OutputDir::create: exclusive, no link followed). Throws
  // std::runtime_error on failure. An invalid `dir` writes nothing: the bytes are only hashed
  // (stress trials need the hash only).
  OutputFile(const OutputDir& dir, std::string name, bool hash);
  ~OutputFile();  // flushes; leaves the .partial file if commit() was not called
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Appends text to the buffer; writes the buffer out once it is large.
  void append(std::string_view text) {
    if (size_ + text.size() > kCapacity) flush();
    if (text.size() > kCapacity) return write_through(text);
    std::memcpy(buffer_.get() + size_, text.data(), text.size());
    size_ += text.size();
  }
  // Room for `n` bytes (n <= 64 KiB) at the buffer's tail, for writing a row in place; then
  // commit_reserved(used) keeps the first `used` of them.
  char* reserve(std::size_t n) {
    if (size_ + n > kCapacity) flush();
    return buffer_.get() + size_;
  }
  void commit_reserved(std::size_t used) { size_ += used; }
  // Ends a row: flushes once the buffer holds more than kFlushBytes.
  void end_row() {
    buffer_[size_++] = '\n';
    if (size_ >= kFlushBytes) flush();
  }

  void flush();  // writes every complete buffered byte to the file
  // Flushes and fsyncs `<name>.partial`; then rename() gives it its final name. Two steps, so
  // that several files are renamed only once all of them are safely written.
  void sync();
  void rename();
  void commit() { sync(), rename(); }
  std::string sha256_hex();  // only if constructed with hash = true; call after the last write
  const std::string& name() const { return name_; }

 private:
  void write_through(std::string_view text);

  void write_to_disk(const char* data, std::size_t size);
  static constexpr std::size_t kFlushBytes = 1 << 16;
  static constexpr std::uint64_t kWritebackBytes = 1 << 20;
  // Room for one more row of any width after kFlushBytes (end_row needs no bounds check).
  static constexpr std::size_t kCapacity = kFlushBytes + (1 << 16);
  OutputDir dir_;
  std::string name_;
  std::string partial_name_;
  std::string
      partial_display_;  // "DIR/name.partial" for messages, made once: flush allocates nothing
  int fd_ = -1;
  std::unique_ptr<char[]> buffer_;
  std::size_t size_ = 0;
  std::unique_ptr<Sha256> sha_;
  bool committed_ = false;
  std::uint64_t written_ = 0, writeback_from_ = 0;  // bytes written; write-back started below
};

}  // namespace cmasim
