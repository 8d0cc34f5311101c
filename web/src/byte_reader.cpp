#include "byte_reader.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace cmasim::web {

ByteReader::ByteReader(std::string_view memory)
    : at_(memory.data()), end_(memory.data() + memory.size()) {}

ByteReader::ByteReader(int fd, std::uint64_t limit)
    : fd_(fd), buffer_(std::size_t{1} << 16), limit_(limit) {}

ByteReader::~ByteReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool ByteReader::refill() {
  if (fd_ < 0 || !error_.empty()) return false;
  if (read_ >= limit_) {
    // One byte past the limit tells a file that grew from one that ends exactly there.
    char extra = 0;
    if (::read(fd_, &extra, 1) == 1)
      error_ = "grew past " + std::to_string(limit_) + " bytes while it was read";
    return false;
  }
  for (;;) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<std::uint64_t>(buffer_.size(), limit_ - read_));
    const ssize_t n = ::read(fd_, buffer_.data(), want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) error_ = std::strerror(errno);
    if (n <= 0) return false;
    read_ += static_cast<std::uint64_t>(n);
    at_ = buffer_.data();
    end_ = at_ + n;
    return true;
  }
}

}  // namespace cmasim::web
