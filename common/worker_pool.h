// Runs independent pieces of one step on a few threads (a TBB arena). Users
// keep results deterministic by making the pieces independent (each touches
// only its own robot) and doing whatever needs an order (random draws,
// messages, shared metrics) before or after, in index order.
#pragma once

#include <functional>
#include <memory>

namespace rendezvous {

class WorkerPool {
 public:
  // `threads` <= 1: ForEach runs the pieces in order on the caller's thread.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return threads_; }
  // body(0) ... body(count - 1), in any order and at once; returns when all
  // are done. An exception from a piece is rethrown here.
  void ForEach(int count, const std::function<void(int)>& body);

 private:
  struct Arena;
  const int threads_;
  std::unique_ptr<Arena> arena_;
};

// pool->ForEach(count, body), or the pieces in order on this thread when
// `pool` is null.
void ForEachOn(WorkerPool* pool, int count, const std::function<void(int)>& body);

// The threads a run may use by default: the machine's cores.
int DefaultThreadCount();

}  // namespace rendezvous
