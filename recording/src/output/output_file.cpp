#include "output/output_file.hpp"

#include <fcntl.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace cmasim {
namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path) {
  throw std::runtime_error(what + " '" + path + "': " + std::strerror(errno));
}

void write_all(int fd, const char* data, std::size_t size, const std::string& path) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", path);
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

}  // namespace

struct Sha256::Ctx {
  EVP_MD_CTX* md = nullptr;
};

Sha256::Sha256() : ctx_(std::make_unique<Ctx>()) {
  ctx_->md = EVP_MD_CTX_new();
  if (!ctx_->md || EVP_DigestInit_ex(ctx_->md, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("OpenSSL: cannot initialise SHA-256");
}
Sha256::~Sha256() {
  EVP_MD_CTX_free(ctx_->md);
}
void Sha256::update(const void* data, std::size_t size) {
  EVP_DigestUpdate(ctx_->md, data, size);
}
std::string Sha256::hex_digest() {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx_->md, digest, &len);
  std::string hex(2 * len, '0');
  static const char* kHex = "0123456789abcdef";
  for (unsigned int i = 0; i < len; ++i) {
    hex[2 * i] = kHex[digest[i] >> 4];
    hex[2 * i + 1] = kHex[digest[i] & 15];
  }
  return hex;
}

OutputFile::OutputFile(const OutputDir& dir, std::string name, bool hash)
    : dir_(dir),
      name_(std::move(name)),
      partial_name_(name_ + ".partial"),
      partial_display_(dir_.display(partial_name_)) {
  if (dir_.valid()) fd_ = dir_.create(partial_name_);
  buffer_ = std::make_unique<char[]>(kCapacity + 1);
  if (hash) sha_ = std::make_unique<Sha256>();
}

OutputFile::~OutputFile() {
  try {
    if (!committed_) flush();
  } catch (...) {
    // Destructors must not throw; the .partial file keeps what was written.
  }
  if (fd_ >= 0) ::close(fd_);
}

void OutputFile::flush() {
  if (size_ == 0) return;
  if (sha_) sha_->update(buffer_.get(), size_);
  // The buffer is emptied whatever happens: a failed write is not retried byte by byte.
  const std::size_t n = size_;
  size_ = 0;
  if (fd_ >= 0) write_to_disk(buffer_.get(), n);
}

void OutputFile::write_through(std::string_view text) {
  if (sha_) sha_->update(text.data(), text.size());
  if (fd_ >= 0) write_to_disk(text.data(), text.size());
}

void OutputFile::write_to_disk(const char* data, std::size_t size) {
  write_all(fd_, data, size, partial_display_);
  written_ += size;
  // Start the kernel's write-back of every full MiB now, in the background, so the fsync of
  // commit() finds little left to write (it was the largest fixed cost of a short run). Only a
  // hint: a file system that does not support it just writes back later.
  if (written_ - writeback_from_ >= kWritebackBytes) {
    ::sync_file_range(fd_, static_cast<off64_t>(writeback_from_),
                      static_cast<off64_t>(written_ - writeback_from_), SYNC_FILE_RANGE_WRITE);
    writeback_from_ = written_;
  }
}

void OutputFile::sync() {
  flush();
  committed_ = true;
  if (fd_ < 0) return;
  if (::fsync(fd_) != 0 && errno != EINVAL) fail("cannot sync", partial_display_);
  // close() is where some file systems (NFS, and tmpfs never) report a deferred write error.
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("cannot write", partial_display_);
}

void OutputFile::rename() {
  if (dir_.valid()) dir_.rename(partial_name_, name_);
}

std::string OutputFile::sha256_hex() {
  return sha_ ? sha_->hex_digest() : std::string();
}

}  // namespace cmasim
