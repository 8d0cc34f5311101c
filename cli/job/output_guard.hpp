#pragma once
// What every command that writes a folder does before it writes: one message for results that
// are already there (--force replaces them), and a guard that takes away the folders a command
// created when it then fails before writing anything (a rejected `run --depth` left an empty
// out/<world>/ behind). Used by run_job (run, render, Python's cmasim.run), stress, verify and
// render --at.
#include <string>
#include <vector>

namespace cmasim {

// "'OUT' already holds results; pass --force to overwrite them": the same words everywhere.
std::string already_holds_results(const std::string& out);

// Remembers which of `path` and its ancestors do not exist yet. Unless keep() is called, the
// destructor removes those folders again, from `path` up, as long as they are empty (rmdir: a
// link is never followed, and a folder another process has meanwhile written into stays). A
// folder that existed before is never touched.
class NewFolderGuard {
 public:
  explicit NewFolderGuard(const std::string& path);
  ~NewFolderGuard();
  NewFolderGuard(const NewFolderGuard&) = delete;
  NewFolderGuard& operator=(const NewFolderGuard&) = delete;

  bool created() const { return !created_.empty(); }  // `path` itself did not exist
  void keep() { created_.clear(); }                   // the command wrote its results: they stay

 private:
  std::vector<std::string> created_;  // the missing folders, `path` first
};

}  // namespace cmasim
