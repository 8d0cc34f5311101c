#include "input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cmasim::web {
namespace {

std::string kind_of(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISLNK(mode)) return "is a symbolic link (links are not followed)";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a file";
  if (S_ISDIR(mode)) return "is a directory, not a file";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a file";
  if (S_ISSOCK(mode)) return "is a socket, not a file";
  return "is not a regular file";
}

}  // namespace

std::string what_is_there(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0)
    return errno == ENOENT ? "missing" : std::string("cannot be read: ") + std::strerror(errno);
  return kind_of(st.st_mode);
}

std::unique_ptr<ByteReader> open_input(const std::string& path, std::uint64_t max_bytes,
                                       std::string& problem, const std::string& bound) {
  const auto fail = [&](const std::string& what) {
    problem = path + ": error: " + what;
    return nullptr;
  };
  // O_NOFOLLOW: a link is refused, not read; O_NONBLOCK: a FIFO swapped in after lstat does not
  // block open (fstat then refuses it).
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) {
    const int e = errno;
    const std::string what = what_is_there(path);
    if (!what.empty()) return fail(what);
    return fail(std::string("cannot be opened: ") + std::strerror(e));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return fail(kind_of(st.st_mode).empty() ? "is not a regular file" : kind_of(st.st_mode));
  }
  const auto bytes = static_cast<std::uint64_t>(st.st_size);
  if (bytes > max_bytes) {
    ::close(fd);
    return fail("is " + std::to_string(bytes) + " bytes, more than the " +
                std::to_string(max_bytes) + " allowed for it (" + bound + ")");
  }
  // Reads block from here on (a regular file never blocks; the flag only matters for open).
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return std::make_unique<ByteReader>(fd, max_bytes);
}

}  // namespace cmasim::web
