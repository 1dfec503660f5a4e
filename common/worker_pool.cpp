#include "common/worker_pool.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <thread>

namespace rendezvous {

struct WorkerPool::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

WorkerPool::WorkerPool(int threads)
    : threads_(std::max(1, threads)), arena_(threads_ > 1 ? std::make_unique<Arena>(threads_) : nullptr) {}

WorkerPool::~WorkerPool() = default;

void WorkerPool::ForEach(int count, const std::function<void(int)>& body) {
  if (!arena_ || count <= 1) {
    for (int index = 0; index < count; ++index) body(index);
    return;
  }
  // One piece per task: pieces are few (robots) and uneven (one plans, the
  // others drive on).
  arena_->arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, count, 1),
        [&](const tbb::blocked_range<int>& range) {
          for (int index = range.begin(); index != range.end(); ++index) body(index);
        },
        tbb::simple_partitioner());
  });
}

void ForEachOn(WorkerPool* pool, int count, const std::function<void(int)>& body) {
  if (pool) {
    pool->ForEach(count, body);
  } else {
    for (int index = 0; index < count; ++index) body(index);
  }
}

int DefaultThreadCount() { return std::max(1u, std::thread::hardware_concurrency()); }

}  // namespace rendezvous
