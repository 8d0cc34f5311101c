#pragma once
// A pool of forked child processes, J at a time: the loop `cmasim stress` and `cmasim sweep`
// share. Each child runs a function of the parent's image (fork, no exec) and sends what it
// likes through a pipe; the parent polls every pipe, kills a child past its time limit, reaps
// each one, and on a stop request kills and reaps them all. What a child sends and what its exit
// status means are the caller's.
#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <span>
#include <string>

namespace cmasim::batch {

struct ForkedChild {
  int index = 0;  // the caller's number for the job
  pid_t pid = -1;
  int fd = -1;  // read end of the child's pipe; EOF once the child has exited
  std::chrono::steady_clock::time_point start;
  std::string output;  // everything the child wrote into its pipe
};

// Forks a child that runs child_main(write_fd) with SIGINT and SIGTERM at their default action;
// child_main must end the child (_exit). Throws std::runtime_error if the pipe or fork fails.
ForkedChild fork_child(int index, const std::function<void(int write_fd)>& child_main);

struct ChildPoolOptions {
  int jobs = 1;                             // children at once
  double timeout_s = 0.0;                   // wall seconds before a child is killed; <= 0: never
  const std::atomic<bool>* stop = nullptr;  // polled at least every 200 ms
  std::function<void()> after_poll;         // e.g. a progress line; after every poll round
};

// Starts start(i) for every i of `todo`, in order, `jobs` at a time, and calls finished(child,
// waitpid status, timed_out) for each one that ends. A child that exits unsuccessfully while a
// stop is requested was killed along with the user's Ctrl-C: it is reaped, not reported.
// Returns false if a stop request ended the pool (every running child killed and reaped).
bool run_child_pool(
    std::span<const int> todo, const ChildPoolOptions& options,
    const std::function<ForkedChild(int index)>& start,
    const std::function<void(ForkedChild& child, int status, bool timed_out)>& finished);

}  // namespace cmasim::batch
