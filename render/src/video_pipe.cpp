// ffmpeg as a child process reading raw RGBA frames from a pipe.
#include "cmasim/render/video_pipe.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cmasim/render/render_error.hpp"

extern char** environ;

namespace cmasim::render {
namespace {

// Blocks SIGPIPE in this thread for the scope; a SIGPIPE raised meanwhile is consumed, so a
// dead reader shows up as EPIPE only. The process-wide disposition is left alone.
class SigpipeGuard {
 public:
  SigpipeGuard() {
    sigemptyset(&pipe_);
    sigaddset(&pipe_, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_, &old_);
  }
  ~SigpipeGuard() {
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE) == 1 && sigismember(&old_, SIGPIPE) == 0) {
      const timespec zero{0, 0};
      while (sigtimedwait(&pipe_, nullptr, &zero) == -1 && errno == EINTR) {
      }
    }
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  SigpipeGuard(const SigpipeGuard&) = delete;
  SigpipeGuard& operator=(const SigpipeGuard&) = delete;

 private:
  sigset_t pipe_;
  sigset_t old_;
};

std::string format_fps(double fps) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", fps);
  return buf;
}

}  // namespace

bool find_on_path(const std::string& program) {
  if (program.empty()) return false;
  if (program.find('/') != std::string::npos) return access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    std::size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    std::string dir = dirs.substr(start, end - start);
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + program;
    struct stat st {};
    if (stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        access(candidate.c_str(), X_OK) == 0) {
      return true;
    }
    start = end + 1;
  }
  return false;
}

VideoPipe::VideoPipe(const std::string& ffmpeg, const OutputDir& dir, const std::string& name,
                     int width, int height, double fps, const std::string& log_name)
    : dir_(dir),
      name_(name),
      log_name_(log_name),
      out_path_(dir.display(name)),
      log_path_(dir.display(log_name)),
      width_(width),
      height_(height) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw RenderError("video needs an even width and height (yuv420p), got " +
                      std::to_string(width) + "x" + std::to_string(height));
  }
  if (!(fps > 0.0) || fps > 1000.0) throw RenderError("video fps must be in (0, 1000]");
  if (!find_on_path(ffmpeg)) {
    throw RenderError("'" + ffmpeg +
                      "' not found on PATH: install ffmpeg (apt-get install ffmpeg) or write PNG "
                      "frames instead");
  }
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = format_fps(fps);
  // Frames arrive top-down, as ffmpeg expects: no vflip. The output is the file cmasim created,
  // as fd 3 (/dev/fd/3 reopens that very file, seekable, as MP4 needs). +faststart moves the
  // index (moov atom) to the front when the file is closed, so a browser can play it while it
  // downloads.
  std::vector<std::string> args = {
      ffmpeg,     "-hide_banner",  "-loglevel", "error",   "-y",        "-f",         "rawvideo",
      "-pix_fmt", "rgba",          "-s",        size,      "-r",        rate,         "-i",
      "-",        "-an",           "-pix_fmt",  "yuv420p", "-movflags", "+faststart", "-f",
      "mp4",      "file:/dev/fd/3"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int video_fd = -1, log_fd = -1;
  try {
    dir_.remove(name_);  // a stale video of an earlier run must not look like this one's
    video_fd = dir_.create(name_ + ".partial");
    log_fd = dir_.create(log_name_);
    // Above the child's 0..3, so that every dup2 below really copies (and clears close-on-exec).
    for (int* fd : {&video_fd, &log_fd}) {
      const int moved = ::fcntl(*fd, F_DUPFD_CLOEXEC, 10);
      if (moved < 0) throw std::runtime_error(std::string("fcntl: ") + std::strerror(errno));
      ::close(*fd);
      *fd = moved;
    }
  } catch (const std::exception& e) {
    if (video_fd >= 0) ::close(video_fd);
    if (log_fd >= 0) ::close(log_fd);
    throw RenderError(e.what());
  }
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    ::close(video_fd);
    ::close(log_fd);
    throw RenderError(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  posix_spawn_file_actions_adddup2(&actions, video_fd, 3);
  // Own process group: a Ctrl-C meant for cmasim must not kill the encoder mid-file; cmasim
  // stops the run and closes the pipe, and ffmpeg then finishes the file. Default signal
  // dispositions and an empty mask, whatever the parent had.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int sig : {SIGPIPE, SIGINT, SIGTERM}) sigaddset(&defaults, sig);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const int rc = posix_spawnp(&pid_, ffmpeg.c_str(), &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  ::close(video_fd);
  ::close(log_fd);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw RenderError("cannot start " + ffmpeg + ": " + std::strerror(rc));
  }
  fd_ = fds[1];
}

VideoPipe::~VideoPipe() {
  try {
    close();
  } catch (const RenderError&) {
    // Reported by an explicit close(); a destructor must not throw.
  }
}

void VideoPipe::write_frame(const std::uint8_t* rgba) {
  if (fd_ < 0) throw RenderError("video " + out_path_ + " is closed");
  SigpipeGuard guard;
  std::size_t left = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4;
  const std::uint8_t* p = rgba;
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      throw RenderError("ffmpeg stopped reading frames for " + out_path_ + " (" + std::strerror(e) +
                        "); see " + log_path_);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void VideoPipe::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (pid_ <= 0) return;
  int status = 0;
  pid_t r;
  do {
    r = waitpid(pid_, &status, 0);
  } while (r < 0 && errno == EINTR);
  pid_ = -1;
  if (r < 0) throw RenderError("waitpid(ffmpeg): " + std::string(std::strerror(errno)));
  if (WIFSIGNALED(status)) {
    throw RenderError("ffmpeg was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
                      strsignal(WTERMSIG(status)) + ") while writing " + out_path_ +
                      "; the video is incomplete (" + name_ + ".partial); see " + log_path_);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw RenderError("ffmpeg failed (exit status " + std::to_string(WEXITSTATUS(status)) +
                      ") writing " + out_path_ + "; the video is incomplete (" + name_ +
                      ".partial); see " + log_path_);
  }
  try {
    dir_.rename(name_ + ".partial", name_);
  } catch (const std::exception& e) {
    throw RenderError(e.what());
  }
  // A clean run with -loglevel error leaves an empty log: do not litter the output.
  struct stat st {};
  if (::fstatat(dir_.fd(), log_name_.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && st.st_size == 0)
    ::unlinkat(dir_.fd(), log_name_.c_str(), 0);
}

}  // namespace cmasim::render
