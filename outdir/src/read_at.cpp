// Reading and copying files of a folder through its fd: no link followed, no FIFO opened
// blocking, no byte read past a bound fixed before the first read.
#include "cmasim/outdir/read_at.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string_view>
#include <vector>

#include "cmasim/outdir/output_dir.hpp"

namespace cmasim {
namespace {

std::string kind_of(const struct stat& st) {
  if (S_ISREG(st.st_mode)) return "a file";
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (S_ISLNK(st.st_mode)) return "a symbolic link";
  if (S_ISFIFO(st.st_mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "a device";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a regular file";
}

// "is a FIFO (named pipe), not a file" for an entry that is there but is not what is wanted.
std::string not_a(int dirfd, const std::string& name, const char* wanted, int open_errno) {
  const std::string kind = entry_kind_at(dirfd, name);
  if (kind.empty()) return "not found (no such file)";
  if (kind == "a file" || kind == "a directory")
    return std::string("cannot be opened: ") + std::strerror(open_errno);
  return "is " + kind + ", not " + wanted +
         (kind == "a symbolic link" ? " (links are never followed)" : "");
}

bool write_all(int fd, const char* p, std::size_t n, off_t at) {
  while (n > 0) {
    const ssize_t w = ::pwrite(fd, p, n, at);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
    at += w;
  }
  return true;
}

// Copies [from, to) of `in` to the same place in `out`; false with errno set.
bool copy_range(int in, int out, off_t from, off_t to, std::vector<char>& buf) {
  while (from < to) {
    const std::size_t want =
        static_cast<std::size_t>(std::min<off_t>(to - from, static_cast<off_t>(buf.size())));
    const ssize_t n = ::pread(in, buf.data(), want, from);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (n == 0) return true;  // the file shrank meanwhile: the rest stays a hole
    if (!write_all(out, buf.data(), static_cast<std::size_t>(n), from)) return false;
    from += n;
  }
  return true;
}

}  // namespace

ScopedFd::~ScopedFd() {
  if (fd_ >= 0) ::close(fd_);
}

std::string entry_kind_at(int dirfd, const std::string& name) {
  struct stat st {};
  if (::fstatat(dirfd, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) return "";
  return kind_of(st);
}

int open_regular_at(int dirfd, const std::string& name, std::uint64_t max_bytes,
                    std::uint64_t& size, std::string& error) {
  const int fd =
      ::openat(dirfd, name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    error = e == EACCES ? "cannot be read: permission denied" : not_a(dirfd, name, "a file", e);
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    error = "is " + kind_of(st) + ", not a file";
    ::close(fd);
    return -1;
  }
  size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    error = "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
            " allowed";
    ::close(fd);
    return -1;
  }
  return fd;
}

int read_bounded(int fd, std::uint64_t size_hint, std::uint64_t max_bytes, std::string& text) {
  const std::size_t limit = static_cast<std::size_t>(max_bytes);
  text.assign(std::min<std::size_t>(static_cast<std::size_t>(size_hint), limit) + 1, '\0');
  std::size_t got = 0;
  for (;;) {
    if (got == text.size()) {
      if (text.size() > limit) break;
      text.resize(std::min<std::size_t>(2 * text.size() + 1, limit + 1));
    }
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > limit) return -1;
  text.resize(got);
  return 0;
}

bool read_regular_at(int dirfd, const std::string& name, std::uint64_t max_bytes, std::string& text,
                     std::string& error, bool* missing) {
  if (missing) *missing = false;
  std::uint64_t size = 0;
  const int fd = open_regular_at(dirfd, name, max_bytes, size, error);
  if (fd < 0) {
    if (missing) *missing = entry_kind_at(dirfd, name).empty();
    return false;
  }
  const int r = read_bounded(fd, size, max_bytes, text);
  ::close(fd);
  if (r > 0) error = std::string("cannot be read: ") + std::strerror(r);
  if (r < 0)
    error = "grew past the " + std::to_string(max_bytes) + " bytes allowed while it was read";
  return r == 0;
}

int open_dir_at(int dirfd, const std::string& name, std::string& error, bool* missing) {
  if (missing) *missing = false;
  const int fd = ::openat(dirfd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd >= 0) return fd;
  const int e = errno;
  if (missing) *missing = entry_kind_at(dirfd, name).empty();
  error = e == EACCES ? "cannot be read: permission denied" : not_a(dirfd, name, "a directory", e);
  return -1;
}

std::vector<std::string> names_at(int dirfd, std::size_t max_names) {
  std::vector<std::string> names;
  const int own = ::openat(dirfd, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);  // readdir's own fd
  DIR* d = own < 0 ? nullptr : ::fdopendir(own);
  if (!d) {
    if (own >= 0) ::close(own);
    return names;
  }
  while (const dirent* e = ::readdir(d)) {
    const std::string_view n = e->d_name;
    if (n == "." || n == "..") continue;
    names.emplace_back(n);
    if (names.size() > max_names) break;
  }
  ::closedir(d);
  return names;
}

bool copy_regular_at(int dirfd, const std::string& name, std::uint64_t max_bytes,
                     const OutputDir& to, const std::string& to_name, std::string& error) {
  std::uint64_t size = 0;
  const int in = open_regular_at(dirfd, name, max_bytes, size, error);
  if (in < 0) return false;
  const std::string tmp = to_name + ".tmp";
  int out = -1;
  try {
    out = to.create(tmp);
  } catch (const std::exception& e) {
    error = e.what();
    ::close(in);
    return false;
  }
  std::vector<char> buf(std::size_t{1} << 20);
  const off_t end = static_cast<off_t>(size);
  bool ok = true;
  // Data regions only (SEEK_DATA / SEEK_HOLE); where the file system cannot tell, all of it.
  for (off_t at = 0; ok && at < end;) {
    off_t data = ::lseek(in, at, SEEK_DATA);
    if (data < 0) {
      if (errno == ENXIO) break;  // only a hole is left
      data = at;                  // SEEK_DATA unsupported: copy densely
    }
    if (data >= end) break;
    off_t hole = ::lseek(in, data, SEEK_HOLE);
    if (hole < 0 || hole > end) hole = end;
    ok = copy_range(in, out, data, hole, buf);
    at = hole;
  }
  int e = ok ? 0 : errno;
  if (ok && (::ftruncate(out, end) != 0 || ::fsync(out) != 0)) ok = false, e = errno;
  ::close(in);
  ::close(out);
  if (ok) {
    try {
      to.rename(tmp, to_name);
      return true;
    } catch (const std::exception& ex) {
      error = ex.what();
    }
  } else {
    error = std::string("cannot be copied: ") + std::strerror(e);
  }
  try {
    to.remove(tmp);
  } catch (const std::exception&) {
  }
  return false;
}

}  // namespace cmasim
