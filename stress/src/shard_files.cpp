// Copying a shard's fail files and meshes into the merged campaign's folder (shard_files.hpp).
#include "cmasim/stress/shard_files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace cmasim::stress {
namespace {

// The loader reads no more than this of a world (fail_*.yaml) or a mesh (docs/security.md), so
// a larger file is not one a campaign wrote.
constexpr std::uint64_t kMaxWorldBytes = 16ull << 20;
constexpr std::uint64_t kMaxMeshBytes = 128ull << 20;
// models/meshes/crate.obj is what a campaign writes; a crafted shard gets no deeper than this.
constexpr int kMaxDepth = 4;

[[noreturn]] void fail(const std::string& what, const std::string& path, int e) {
  throw std::runtime_error("cannot " + what + " '" + path + "': " + std::strerror(e));
}

struct Entry {
  std::string name;
  bool is_dir = false;
};

// The entries of the folder `fd` that are regular files or folders (never links: d_type and
// fstatat without following).
std::vector<Entry> entries(int fd) {
  std::vector<Entry> out;
  for (const std::string& n : folder_entries(fd)) {
    struct stat st {};
    if (::fstatat(fd, n.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) continue;
    if (S_ISREG(st.st_mode) || S_ISDIR(st.st_mode)) out.push_back({n, S_ISDIR(st.st_mode)});
  }
  return out;
}

// The regular file `name` in `fd`, read whole: opened without following a link and without
// blocking (a FIFO swapped in after the listing), checked again after opening.
std::string read_regular(int fd, const std::string& name, const std::string& shown,
                         std::uint64_t max_bytes) {
  const int f = ::openat(fd, name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (f < 0) fail("read", shown, errno);
  struct stat st {};
  if (::fstat(f, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(f);
    throw std::runtime_error("cannot read '" + shown + "': not a regular file");
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    ::close(f);
    throw std::runtime_error("'" + shown + "' is " + std::to_string(st.st_size) +
                             " bytes, more than the " + std::to_string(max_bytes) +
                             " a campaign writes");
  }
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(f, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(f);
      fail("read", shown, e);
    }
    if (n == 0) break;  // shrank meanwhile: what is there
    got += static_cast<std::size_t>(n);
  }
  ::close(f);
  text.resize(got);
  return text;
}

void copy_tree(int from, const std::string& shown, const OutputDir& to, int depth) {
  if (depth > kMaxDepth) return;
  for (const Entry& e : entries(from)) {
    const std::string path = shown + "/" + e.name;
    if (!e.is_dir) {
      to.write_atomically(e.name, read_regular(from, e.name, path, kMaxMeshBytes));
      continue;
    }
    const int sub = ::openat(from, e.name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (sub < 0) continue;  // replaced by something else since the listing
    try {
      copy_tree(sub, path, to.subdir(e.name), depth + 1);
    } catch (...) {
      ::close(sub);
      throw;
    }
    ::close(sub);
  }
}

}  // namespace

void copy_shard_files(const std::string& shard_dir, const OutputDir& out) {
  // The shard folder itself may be named through a link (it is input); nothing below it is.
  const int dir = ::open(shard_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) fail("open", shard_dir, errno);
  try {
    for (const Entry& e : entries(dir)) {
      const std::string path = shard_dir + "/" + e.name;
      if (!e.is_dir && e.name.rfind("fail_", 0) == 0)
        out.write_atomically(e.name, read_regular(dir, e.name, path, kMaxWorldBytes));
      if (e.is_dir && e.name == "models") {
        const int sub = ::openat(dir, "models", O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (sub < 0) continue;
        try {
          copy_tree(sub, path, out.subdir("models"), 1);
        } catch (...) {
          ::close(sub);
          throw;
        }
        ::close(sub);
      }
    }
  } catch (...) {
    ::close(dir);
    throw;
  }
  ::close(dir);
}

}  // namespace cmasim::stress
