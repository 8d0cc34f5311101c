// OutputDir: every result file goes through one directory fd, and no link in it is followed.
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <vector>

#include "cmasim/outdir/output_dir.hpp"

namespace cmasim {

struct OutputDir::Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

namespace {

std::string errno_text(int e) {
  return std::strerror(e);
}

[[noreturn]] void fail(const std::string& what, const std::string& path, int e) {
  throw std::runtime_error("cannot " + what + " '" + path + "': " + errno_text(e));
}

// What `path` is, for a message: "a file", "a symlink", ...
std::string kind_of(const struct stat& st) {
  if (S_ISREG(st.st_mode)) return "a file";
  if (S_ISLNK(st.st_mode)) return "a symbolic link";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "a device";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a directory";
}

int open_dir_nofollow(int at, const char* name) {
  return ::openat(at, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
}

void write_all(int fd, std::string_view text, const std::string& display) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write", display, errno);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace

bool is_safe_path_component(std::string_view name, std::string* why) {
  const auto bad = [&](const char* reason) {
    if (why) *why = reason;
    return false;
  };
  if (name.empty()) return bad("it is empty");
  if (name == "." || name == "..") return bad("it names a directory ('.' or '..')");
  if (name.size() > 255) return bad("it is longer than 255 bytes");
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/') return bad("it contains '/'");
    if (c == '\\') return bad("it contains '\\'");
    if (u == 0) return bad("it contains a NUL byte");
    if (u < 0x20 || u == 0x7f) return bad("it contains a control character");
  }
  return true;
}

OutputDir OutputDir::open(const std::string& path) {
  if (path.empty()) throw OutputDirError("the output directory name is empty");
  if (path.find('\0') != std::string::npos)
    throw OutputDirError("the output directory name contains a NUL byte");
  if (path.size() >= PATH_MAX)
    throw OutputDirError("the output directory name is " + std::to_string(path.size()) +
                         " bytes long, more than the system's limit of " +
                         std::to_string(PATH_MAX - 1));
  std::filesystem::path p(path);
  std::string leaf = p.filename().string();
  std::filesystem::path parent = p.parent_path();
  if (leaf.empty() || leaf == "." || leaf == "..") {
    // "out/", "." or "a/..": open it as given; it must already be a real directory.
    leaf = ".";
    parent = p;
  }
  if (parent.empty()) parent = ".";
  // The parents are the user's own choice of place (they may be links, e.g. /tmp on some
  // systems); only the output folder itself must be a real directory.
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec)
    throw OutputDirError("cannot create the output directory '" + path + "': " + ec.message() +
                         " (at '" + parent.string() + "')");
  const int parent_fd = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (parent_fd < 0)
    throw OutputDirError("cannot open the output directory's parent '" + parent.string() +
                         "': " + errno_text(errno));
  if (::mkdirat(parent_fd, leaf.c_str(), 0755) != 0 && errno != EEXIST) {
    const int e = errno;
    ::close(parent_fd);
    throw OutputDirError("cannot create the output directory '" + path + "': " + errno_text(e));
  }
  const int fd = open_dir_nofollow(parent_fd, leaf.c_str());
  const int e = errno;
  struct stat st {};
  const bool have_stat =
      fd < 0 && ::fstatat(parent_fd, leaf.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0;
  ::close(parent_fd);
  if (fd < 0) {
    if (have_stat && !S_ISDIR(st.st_mode))
      throw OutputDirError("the output directory '" + path + "' is " + kind_of(st) +
                           (S_ISLNK(st.st_mode) ? " (links are never followed in output; pass "
                                                  "the directory it points to)"
                                                : ""));
    throw OutputDirError("cannot open the output directory '" + path + "': " + errno_text(e));
  }
  // A directory we can list but not write to (read-only or virtual file systems such as /proc)
  // is bad input too, found now rather than at the first row.
  if (::faccessat(fd, ".", W_OK, AT_EACCESS) != 0) {
    const int e2 = errno;
    ::close(fd);
    throw OutputDirError("cannot write into the output directory '" + path +
                         "': " + errno_text(e2));
  }
  OutputDir d;
  d.fd_ = std::make_shared<Fd>();
  d.fd_->fd = fd;
  d.path_ = path;
  return d;
}

OutputDir OutputDir::open_existing(const std::string& path) {
  const int fd =
      ::open(path.empty() ? "." : path.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw OutputDirError("cannot open the folder '" + path + "': " + errno_text(errno));
  OutputDir d;
  d.fd_ = std::make_shared<Fd>();
  d.fd_->fd = fd;
  d.path_ = path;
  return d;
}

int OutputDir::fd() const {
  return fd_ ? fd_->fd : -1;
}

std::string OutputDir::display(std::string_view name) const {
  std::string s = path_;
  if (!s.empty() && s.back() != '/') s += '/';
  return s.append(name);
}

OutputDir OutputDir::subdir(const std::string& name) const {
  std::string why;
  if (!is_safe_path_component(name, &why))
    throw OutputDirError("bad output folder name '" + name + "': " + why);
  if (::mkdirat(fd(), name.c_str(), 0755) != 0 && errno != EEXIST)
    throw OutputDirError("cannot create '" + display(name) + "': " + errno_text(errno));
  const int sub = open_dir_nofollow(fd(), name.c_str());
  if (sub < 0) {
    struct stat st {};
    if (::fstatat(fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISDIR(st.st_mode))
      throw OutputDirError("'" + display(name) + "' is " + kind_of(st) +
                           ", not a directory; links are never followed in output");
    throw OutputDirError("cannot open '" + display(name) + "': " + errno_text(errno));
  }
  OutputDir d;
  d.fd_ = std::make_shared<Fd>();
  d.fd_->fd = sub;
  d.path_ = display(name);
  return d;
}

int OutputDir::create(const std::string& name) const {
  // A stale file, or a planted link, of this name goes first; O_EXCL then guarantees the file
  // written is the one created here, whatever appears in between.
  if (::unlinkat(fd(), name.c_str(), 0) != 0 && errno != ENOENT) {
    fail("replace", display(name), errno);
  }
  const int f =
      ::openat(fd(), name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (f < 0) fail("create", display(name), errno);
  return f;
}

void OutputDir::rename(const std::string& from, const std::string& to) const {
  if (::renameat(fd(), from.c_str(), fd(), to.c_str()) != 0)
    fail("rename", display(from) + "' to '" + to, errno);
}

bool OutputDir::remove(const std::string& name) const {
  if (::unlinkat(fd(), name.c_str(), 0) == 0) return true;
  if (errno == ENOENT) return false;
  fail("remove", display(name), errno);
}

bool OutputDir::exists(const std::string& name) const {
  struct stat st {};
  return ::fstatat(fd(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0;
}

namespace {

void remove_tree_at(int at, const char* name, const std::string& display) {
  if (::unlinkat(at, name, 0) == 0 || errno == ENOENT) return;
  if (errno != EISDIR && errno != EPERM) fail("remove", display, errno);
  const int sub = open_dir_nofollow(at, name);
  if (sub < 0) fail("remove", display, errno);
  DIR* d = ::fdopendir(sub);
  if (d == nullptr) {
    const int e = errno;
    ::close(sub);
    fail("remove", display, e);
  }
  std::vector<std::string> names;
  while (const dirent* e = ::readdir(d)) {
    const std::string_view n = e->d_name;
    if (n != "." && n != "..") names.emplace_back(n);
  }
  try {
    for (const std::string& n : names) remove_tree_at(::dirfd(d), n.c_str(), display + "/" + n);
  } catch (...) {
    ::closedir(d);
    throw;
  }
  ::closedir(d);
  if (::unlinkat(at, name, AT_REMOVEDIR) != 0 && errno != ENOENT) fail("remove", display, errno);
}

}  // namespace

void OutputDir::remove_tree(const std::string& name) const {
  remove_tree_at(fd(), name.c_str(), display(name));
}

void OutputDir::clear_subdir(const std::string& name, std::string_view suffix) const {
  const int sub = open_dir_nofollow(fd(), name.c_str());
  if (sub < 0) return;  // nothing there (or not a directory: subdir() will say so)
  DIR* d = ::fdopendir(sub);
  if (d == nullptr) {
    ::close(sub);
    return;
  }
  std::vector<std::string> stale;
  while (const dirent* e = ::readdir(d)) {
    const std::string_view n = e->d_name;
    if (n.size() >= suffix.size() && n.substr(n.size() - suffix.size()) == suffix)
      stale.emplace_back(n);
  }
  for (const std::string& n : stale) ::unlinkat(::dirfd(d), n.c_str(), 0);
  ::closedir(d);
}

std::vector<std::string> OutputDir::list() const {
  std::vector<std::string> names;
  const int dup = open_dir_nofollow(fd(), ".");
  if (dup < 0) return names;
  DIR* d = ::fdopendir(dup);
  if (d == nullptr) {
    ::close(dup);
    return names;
  }
  while (const dirent* e = ::readdir(d)) {
    const std::string_view n = e->d_name;
    if (n != "." && n != "..") names.emplace_back(n);
  }
  ::closedir(d);
  return names;
}

void OutputDir::write_atomically(const std::string& name, std::string_view text) const {
  const std::string tmp = name + ".tmp";
  const int f = create(tmp);
  try {
    write_all(f, text, display(tmp));
    if (::fsync(f) != 0 && errno != EINVAL) fail("sync", display(tmp), errno);
  } catch (...) {
    ::close(f);
    ::unlinkat(fd(), tmp.c_str(), 0);
    throw;
  }
  if (::close(f) != 0) {
    const int e = errno;
    ::unlinkat(fd(), tmp.c_str(), 0);
    fail("write", display(tmp), e);
  }
  try {
    rename(tmp, name);
  } catch (...) {
    ::unlinkat(fd(), tmp.c_str(), 0);
    throw;
  }
}

void write_file_atomically(const std::string& path, std::string_view text) {
  const std::filesystem::path p(path);
  std::string dir = p.parent_path().string();
  if (dir.empty()) dir = ".";
  OutputDir::open(dir).write_atomically(p.filename().string(), text);
}

}  // namespace cmasim
