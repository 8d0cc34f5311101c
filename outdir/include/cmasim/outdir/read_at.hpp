#pragma once
// Reading and copying files of a folder someone else may have filled (a sweep folder, a shard's
// run folders) through its directory fd: never following a link, never blocking on a FIFO and
// never reading more than a bound set before the first byte. docs/security.md states the
// promise; tests/loader/hostile_merge_test.sh checks it.
#include <cstdint>
#include <string>
#include <vector>

namespace cmasim {

class OutputDir;

// Closes the fd it holds when it goes out of scope.
class ScopedFd {
 public:
  explicit ScopedFd(int fd = -1) : fd_(fd) {}
  ~ScopedFd();
  ScopedFd(const ScopedFd&) = delete;
  ScopedFd& operator=(const ScopedFd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// What the entry `name` of the folder `dirfd` is, never following a link: "a file", "a
// directory", "a symbolic link", "a FIFO (named pipe)", "a device", "a socket", or "" when
// there is no such entry.
std::string entry_kind_at(int dirfd, const std::string& name);

// Opens `name` of the folder `dirfd` for reading with O_NOFOLLOW|O_NONBLOCK (a link is refused,
// a FIFO never blocks) and checks with fstat that it is a regular file of at most `max_bytes`.
// Returns the fd (the caller closes it), its size in `size`; or -1 with `error` saying what the
// entry is ("is a FIFO (named pipe), not a file", "is 300 bytes, more than the 200 allowed").
int open_regular_at(int dirfd, const std::string& name, std::uint64_t max_bytes,
                    std::uint64_t& size, std::string& error);

// Reads all of the open file `fd` into `text`, at most `limit` bytes (`size_hint`: what fstat
// said). 0 when read, -1 when it holds more than `limit` (whatever fstat said: a file may grow
// while it is read), else the errno of the failed read. Never reads more than limit + 1 bytes.
int read_bounded(int fd, std::uint64_t size_hint, std::uint64_t limit, std::string& text);

// Reads the whole of `name` (as open_regular_at; a file that grows past `max_bytes` while it is
// read is refused too). False with `error` set; `missing` tells "no such entry" apart.
bool read_regular_at(int dirfd, const std::string& name, std::uint64_t max_bytes, std::string& text,
                     std::string& error, bool* missing = nullptr);

// Opens the subfolder `name` of `dirfd` for reading, never through a link and creating nothing.
// -1 with `error` (and `missing` for "no such entry").
int open_dir_at(int dirfd, const std::string& name, std::string& error, bool* missing = nullptr);

// The names in the folder `dirfd` (not "." or ".."), unsorted; at most `max_names` + 1 of them,
// so a folder of millions of entries is told apart without listing it all.
std::vector<std::string> names_at(int dirfd, std::size_t max_names);

// Copies the regular file `name` of `dirfd` (as open_regular_at) into `to` as `to_name`: written
// as `to_name.tmp`, synced and renamed, so a failed copy leaves no partial file of that name.
// Holes of a sparse file stay holes (only the data regions are read and written): the copy never
// takes more disk than the original. False with `error` set.
bool copy_regular_at(int dirfd, const std::string& name, std::uint64_t max_bytes,
                     const OutputDir& to, const std::string& to_name, std::string& error);

}  // namespace cmasim
