#pragma once
// Child processes started with an argv through posix_spawn: no shell ever sees an argument.
#include <sys/types.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cmasim::batch {

struct SpawnOptions {
  std::string stdout_path;  // empty: inherited
  std::string stderr_path;  // empty: inherited
  int stdin_fd =
      -1;  // the child's stdin (duplicated; the caller keeps and closes it); -1: inherited
  std::vector<std::pair<std::string, std::string>> env;  // set (or replaced) in the child
};

// Starts argv[0] (searched on PATH when it has no '/'). Throws std::runtime_error if it cannot.
pid_t spawn_process(const std::vector<std::string>& argv, const SpawnOptions& options = {});

struct ProcessResult {
  int status = 0;                // as from waitpid
  std::string out;               // stdout (at most kMaxCapture bytes; the rest is read and dropped)
  std::string err;               // stderr (likewise)
  bool ok() const;               // exited with 0
  int exit_code() const;         // the exit status, or 128 + signal
  std::string describe() const;  // "exit status 1", "killed by signal 9 (Killed)"
};
inline constexpr std::size_t kMaxCapture = 4u << 20;

// Runs argv to its end, capturing stdout and stderr. Throws std::runtime_error if it cannot
// start (e.g. the program is not installed).
ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::vector<std::pair<std::string, std::string>>& env = {});

// Waits for `pid`; returns its waitpid status (EINTR retried).
int wait_process(pid_t pid);

// The absolute path of the running executable (/proc/self/exe).
std::string self_executable();
// The program's path if `name` is found on PATH (or is an executable path), else "".
std::string find_program(const std::string& name);

// An argv as one line a POSIX shell would read back to the same argv (for messages that tell
// the user what to type; cmasim itself never hands such a line to a shell).
std::string shell_quote(const std::string& arg);
std::string shell_line(const std::vector<std::string>& argv);

// Whether `s` has a control byte (0x00-0x1f, 0x7f): a newline would end a script's comment or
// directive line, an ESC would drive the terminal of whoever reads a message.
bool has_control_byte(std::string_view s);
// `s` with every byte that is not printable ASCII, and the backslash, written as \xNN: safe on
// one line of a script comment or a message, whatever the bytes.
std::string printable(std::string_view s);

}  // namespace cmasim::batch
