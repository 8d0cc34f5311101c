#include "cmasim/batch/child_pool.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace cmasim::batch {
namespace {

using Clock = std::chrono::steady_clock;

int reap(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

ForkedChild fork_child(int index, const std::function<void(int write_fd)>& child_main) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(nullptr);  // nothing buffered may be written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(e));
  }
  if (pid == 0) {
    // The parent decides about interruption; the child just dies with the default action.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::close(fds[0]);
    child_main(fds[1]);
    ::_exit(127);  // child_main must not return
  }
  ::close(fds[1]);
  ForkedChild c;
  c.index = index;
  c.pid = pid;
  c.fd = fds[0];
  c.start = Clock::now();
  return c;
}

bool run_child_pool(
    std::span<const int> todo, const ChildPoolOptions& o,
    const std::function<ForkedChild(int index)>& start,
    const std::function<void(ForkedChild& child, int status, bool timed_out)>& finished) {
  const auto stopping = [&] { return o.stop && o.stop->load(std::memory_order_relaxed); };
  const int jobs = o.jobs > 0 ? o.jobs : 1;
  struct Ended {
    ForkedChild child;
    int status;
    bool timed_out;
  };
  std::vector<ForkedChild> running;
  std::vector<Ended> ended;
  std::vector<pollfd> fds;
  std::size_t next = 0;
  while (next < todo.size() || !running.empty()) {
    if (stopping()) {
      for (ForkedChild& c : running) ::kill(c.pid, SIGKILL);
      for (ForkedChild& c : running) {
        ::close(c.fd);
        reap(c.pid);
      }
      return false;
    }
    while (static_cast<int>(running.size()) < jobs && next < todo.size())
      running.push_back(start(todo[next++]));

    // Wait for output from any child (or 200 ms, to check the stop flag and the time limits).
    fds.clear();
    for (const ForkedChild& c : running) fds.push_back({c.fd, POLLIN, 0});
    const int ready = ::poll(fds.data(), fds.size(), 200);
    if (ready < 0 && errno != EINTR)
      throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
    // fds[j] belongs to the child that was running[j] when poll() was called; k follows the
    // children as finished ones are erased. (Reading a child by a finished one's revents would
    // block on a running child until it ended, and leave the other job slots idle.)
    for (std::size_t j = 0, k = 0; j < fds.size(); ++j) {
      ForkedChild& c = running[k];
      bool done = false, timed_out = false;
      if (ready > 0 && (fds[j].revents & (POLLIN | POLLHUP | POLLERR))) {
        char buf[1 << 14];
        const ssize_t n = ::read(c.fd, buf, sizeof buf);
        if (n > 0) c.output.append(buf, static_cast<std::size_t>(n));
        if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) done = true;
      }
      if (!done && o.timeout_s > 0 &&
          std::chrono::duration<double>(Clock::now() - c.start).count() > o.timeout_s) {
        ::kill(c.pid, SIGKILL);
        done = timed_out = true;
      }
      if (!done) {
        ++k;
        continue;
      }
      ::close(c.fd);
      const int status = reap(c.pid);
      ended.push_back({std::move(c), status, timed_out});
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
    // The free slots get their next children before the ended ones are recorded: recording
    // writes files (and fsyncs them), and a slot left idle meanwhile is a core left idle.
    if (!stopping())
      while (static_cast<int>(running.size()) < jobs && next < todo.size())
        running.push_back(start(todo[next++]));
    for (Ended& e : ended) {
      // Killed along with us by the user's Ctrl-C: not a result.
      if (stopping() && !e.timed_out && !(WIFEXITED(e.status) && WEXITSTATUS(e.status) == 0))
        continue;
      finished(e.child, e.status, e.timed_out);
    }
    ended.clear();
    if (o.after_poll) o.after_poll();
  }
  return true;
}

}  // namespace cmasim::batch
