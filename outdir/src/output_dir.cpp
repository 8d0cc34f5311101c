// OutputDir: every result file goes through one directory fd, and no link in it is followed.
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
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

namespace {

// One folder of the walk below.
struct Step {
  int fd = -1;
  std::string shown;  // the path up to here, as given, for messages
};

void close_all(std::vector<Step>& steps, int base) {
  for (const Step& s : steps) ::close(s.fd);
  steps.clear();
  if (base >= 0) ::close(base);
}

}  // namespace

// The one rule for every output folder, whatever command or caller names it (docs/security.md):
// the path is walked component by component, each opened relative to the one before.
//  - Empty and "." components name nothing: "out", "out/", "out/." and "out//" are the same
//    folder, so a trailing slash (which tab completion adds) cannot turn a refused link into a
//    followed one, as it does for the kernel's O_NOFOLLOW.
//  - The output folder is the last named component that no later ".." climbs out of. It must
//    be a real directory, never a link.
//  - The components before it are the user's choice of place and may be links (/tmp is one on
//    some systems), except one that a later ".." climbs out of: ".." out of a link leads to
//    the parent of the link's target, so the path would not name the folder it seems to.
//  - Missing folders are created with mkdirat in their parent's fd and opened without following
//    a link, so nothing is ever created through one.
OutputDir OutputDir::open_walk(const std::string& path, bool create) {
  if (path.empty()) throw OutputDirError("the output directory name is empty");
  if (path.find('\0') != std::string::npos)
    throw OutputDirError("the output directory name contains a NUL byte");
  if (path.size() >= PATH_MAX)
    throw OutputDirError("the output directory name is " + std::to_string(path.size()) +
                         " bytes long, more than the system's limit of " +
                         std::to_string(PATH_MAX - 1));
  std::vector<std::string> parts;
  for (std::size_t at = 0; at <= path.size();) {
    const std::size_t slash = std::min(path.find('/', at), path.size());
    std::string part = path.substr(at, slash - at);
    if (!part.empty() && part != ".") parts.push_back(std::move(part));
    at = slash + 1;
  }
  // Which named components must be real directories: the output folder itself (the top of a
  // lexical walk) and every one a later ".." climbs out of.
  enum class Must { kAny, kBeTheFolder, kBeClimbedOutOf };
  std::vector<Must> must(parts.size(), Must::kAny);
  {
    std::vector<std::size_t> stack;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (parts[i] != "..") {
        stack.push_back(i);
      } else if (!stack.empty()) {
        must[stack.back()] = Must::kBeClimbedOutOf;
        stack.pop_back();
      }
    }
    if (!stack.empty()) must[stack.back()] = Must::kBeTheFolder;
  }
  const bool absolute = path.front() == '/';
  int base = ::open(absolute ? "/" : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (base < 0)
    throw OutputDirError("cannot open the output directory '" + path + "': " + errno_text(errno));
  std::string base_shown = absolute ? "/" : ".";
  std::vector<Step> steps;  // the named folders below `base` not yet climbed out of
  const auto here = [&] { return steps.empty() ? base : steps.back().fd; };
  const auto shown = [&](const std::string& name) {
    const std::string& at = steps.empty() ? base_shown : steps.back().shown;
    if (at == ".") return name;
    return at.back() == '/' ? at + name : at + "/" + name;
  };
  const auto refuse = [&](const std::string& why) {
    close_all(steps, base);
    throw OutputDirError(why);
  };
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& name = parts[i];
    if (name == "..") {
      if (!steps.empty()) {  // never a link (refused when it was opened): ".." is its parent
        ::close(steps.back().fd);
        steps.pop_back();
        continue;
      }
      // Above where the walk started: the kernel's own "..", which no link can redirect.
      const int up = open_dir_nofollow(base, "..");
      if (up < 0) {
        const int e = errno;
        refuse("cannot open '" + shown("..") + "': " + errno_text(e));
      }
      ::close(base);
      base = up;
      base_shown = shown("..");
      continue;
    }
    const std::string at = shown(name);
    int fd = open_dir_nofollow(here(), name.c_str());
    if (fd < 0 && errno == ENOENT && create) {
      if (::mkdirat(here(), name.c_str(), 0755) != 0 && errno != EEXIST) {
        const int e = errno;
        refuse("cannot create the output directory '" + path + "': " + errno_text(e) +
               (at == path ? "" : " (at '" + at + "')"));
      }
      fd = open_dir_nofollow(here(), name.c_str());
    }
    if (fd < 0) {
      const int e = errno;
      struct stat st {};
      // Not there, or a folder that cannot be opened (no permission): the error says why.
      if (::fstatat(here(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0 || S_ISDIR(st.st_mode))
        refuse("cannot open the output directory '" + path + "': " + errno_text(e) +
               (at == path ? "" : " (at '" + at + "')"));
      if (S_ISLNK(st.st_mode) && must[i] == Must::kBeClimbedOutOf)
        refuse("the output directory '" + path + "' climbs out of the symbolic link '" + at +
               "' with '..' (which leads to the parent of the link's target); pass the "
               "directory it means");
      if (S_ISLNK(st.st_mode) && must[i] == Must::kBeTheFolder)
        refuse("the output directory '" + path + "' is a symbolic link" +
               (at == path ? "" : " ('" + at + "')") +
               " (links are never followed in output; pass the directory it points to)");
      if (!S_ISLNK(st.st_mode))
        refuse(at == path ? "the output directory '" + path + "' is " + kind_of(st)
                          : "cannot open the output directory '" + path + "': '" + at + "' is " +
                                kind_of(st));
      // A link on the way to the output folder: the user's choice of place.
      fd = ::openat(here(), name.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      if (fd < 0) {
        const int e2 = errno;
        refuse("cannot open the output directory '" + path + "': " + errno_text(e2) + " (at '" +
               at + "')");
      }
    }
    steps.push_back({fd, at});
  }
  // The folder the path names: `base` when every named component was climbed out of again.
  int fd = -1;
  if (steps.empty()) {
    fd = base;
    base = -1;
  } else {
    fd = steps.back().fd;
    steps.pop_back();
  }
  close_all(steps, base);
  // A directory we can list but not write to (read-only or virtual file systems such as /proc)
  // is bad input too, found now rather than at the first row.
  if (create && ::faccessat(fd, ".", W_OK, AT_EACCESS) != 0) {
    const int e = errno;
    ::close(fd);
    throw OutputDirError("cannot write into the output directory '" + path + "': " + errno_text(e));
  }
  OutputDir d;
  d.fd_ = std::make_shared<Fd>();
  d.fd_->fd = fd;
  d.path_ = path;
  return d;
}

OutputDir OutputDir::open(const std::string& path) {
  return open_walk(path, true);
}

OutputDir OutputDir::open_existing(const std::string& path) {
  return open_walk(path.empty() ? "." : path, false);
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
  return folder_entries(fd());
}

std::vector<std::string> folder_entries(int dir_fd) {
  std::vector<std::string> names;
  const int dup = open_dir_nofollow(dir_fd, ".");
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
