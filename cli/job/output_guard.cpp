#include "output_guard.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

namespace cmasim {

namespace fs = std::filesystem;

std::string already_holds_results(const std::string& out) {
  return "'" + out + "' already holds results; pass --force to overwrite them";
}

NewFolderGuard::NewFolderGuard(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::path(path).lexically_normal();
  if (!p.empty() && p.filename().empty()) p = p.parent_path();  // "out/room/"
  // Walk up while the component is missing (symlink_status: a dangling link exists).
  while (!p.empty() && p != p.root_path() && p.filename() != "." && p.filename() != ".." &&
         !fs::exists(fs::symlink_status(p, ec))) {
    created_.push_back(p.string());
    p = p.parent_path();
  }
}

NewFolderGuard::~NewFolderGuard() {
  for (const std::string& dir : created_)
    if (::rmdir(dir.c_str()) != 0) break;  // not empty (or not ours): it and its parents stay
}

}  // namespace cmasim
