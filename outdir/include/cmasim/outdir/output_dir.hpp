#pragma once
// The output folder, and whole files in it that are either absent, old or complete.
//
// Every result file is written through an OutputDir: a directory fd opened once with
// O_DIRECTORY|O_NOFOLLOW. Files are created relative to it with openat(O_CREAT|O_EXCL|O_NOFOLLOW)
// and renamed with renameat, so nothing is ever written outside the folder and no link inside it
// is followed: a planted `summary.json.tmp -> /etc/passwd` is removed (the link, not its target)
// and replaced by a fresh file. docs/security.md states the promise;
// tests/loader/cli_hostile_test.sh and tests/loader/writes_only_out_test.sh check it.
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cmasim {

// The output folder cannot be created or opened (exists as a file, a symlink, through a loop,
// a name too long, no permission, a read-only or virtual file system). Bad input: exit 2.
class OutputDirError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputDir {
 public:
  OutputDir() = default;  // writes nothing (valid() is false)
  // Creates `path` (and missing parents, each with mkdirat in its parent, never through a
  // link) and opens it. One rule for every caller: the folder the path names must not be a
  // symbolic link however it is written ("LINK", "LINK/", "LINK/.", "LINK/sub/.."), and no
  // component that a later ".." climbs out of may be one; the components before the folder
  // may be links (the user's choice of place). Throws OutputDirError.
  static OutputDir open(const std::string& path);
  // Opens an existing folder by the same rule, without creating anything.
  static OutputDir open_existing(const std::string& path);

  bool valid() const { return fd_ != nullptr; }
  int fd() const;
  const std::string& path() const { return path_; }
  // "DIR/name", for messages.
  std::string display(std::string_view name) const;

  // A subfolder `name` (one path component), created if missing, never through a link.
  // Throws OutputDirError.
  OutputDir subdir(const std::string& name) const;

  // Creates `name` for writing: a stale file or link of that name is unlinked first (a link is
  // removed, never followed), then openat(O_CREAT|O_EXCL|O_NOFOLLOW). Returns the fd (the caller
  // closes it). Throws std::runtime_error.
  int create(const std::string& name) const;
  // renameat within the folder. Throws std::runtime_error.
  void rename(const std::string& from, const std::string& to) const;
  // unlinkat; false if it did not exist. Never follows a link. Throws on other errors.
  bool remove(const std::string& name) const;
  bool exists(const std::string& name) const;  // fstatat without following links
  // Removes `name` and, if it is a folder, everything in it, never following a link (a link is
  // removed, not its target). Nothing happens if it does not exist. Throws std::runtime_error.
  void remove_tree(const std::string& name) const;
  // Removes every entry of the subfolder `name` whose name ends in `suffix` (stale frames).
  void clear_subdir(const std::string& name, std::string_view suffix) const;
  // Removes every file of this folder whose name ends in `suffix`.
  void clear(std::string_view suffix) const { clear_subdir(".", suffix); }
  // The names in this folder (not "." or ".."), unsorted.
  std::vector<std::string> list() const;

  // Writes `text` to `name` atomically: `name.tmp`, fsync, renameat. On failure nothing of that
  // name is left but the old file, if any (the .tmp is removed). Throws std::runtime_error.
  void write_atomically(const std::string& name, std::string_view text) const;

 private:
  static OutputDir open_walk(const std::string& path, bool create);
  struct Fd;
  std::shared_ptr<Fd> fd_;
  std::string path_;
};

// `path` split into its folder and file name, the folder opened as an OutputDir, and `text`
// written atomically into it (for single output files such as `render --at`'s still).
void write_file_atomically(const std::string& path, std::string_view text);

// The names in the folder open as `dir_fd` (not "." or ".."), unsorted; none if it cannot be
// listed. The fd is not moved or closed (the listing uses a fresh one).
std::vector<std::string> folder_entries(int dir_fd);

// Whether `name` is one safe path component: not empty, not "." or "..", at most 255 bytes,
// no '/', NUL, control character or DEL. World names and camera names must be.
bool is_safe_path_component(std::string_view name, std::string* why = nullptr);

}  // namespace cmasim
