#include "core/work_pool.hpp"

#include <stdexcept>
#include <utility>

namespace covsim {

namespace {
int checked(int threads) {
  if (threads < 1) throw std::invalid_argument("work pool: threads must be >= 1");
  return threads;
}
}  // namespace

WorkPool::WorkPool(int threads)
    : threads_(checked(threads)),
      shares_(std::make_unique<Share[]>(static_cast<std::size_t>(threads))) {
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  try {
    for (int k = 1; k < threads; ++k) workers_.emplace_back([this, k] { worker(k); });
  } catch (...) {
    // A thread that failed to start leaves the ones before it to join here: the destructor
    // does not run for a constructor that throws.
    {
      const std::lock_guard<std::mutex> lk(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
    throw;
  }
}

WorkPool::~WorkPool() {
  {
    const std::lock_guard<std::mutex> lk(m_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkPool::run_items(int n, Call call, void* ctx) {
  if (n <= 0) return;
  if (workers_.empty() || n == 1) {
    for (int i = 0; i < n; ++i) call(ctx, i);
    return;
  }
  {
    const std::lock_guard<std::mutex> lk(m_);
    call_ = call;
    ctx_ = ctx;
    for (int t = 0; t < threads_; ++t) {
      shares_[t].next.store(t * n / threads_, std::memory_order_relaxed);
      shares_[t].end = (t + 1) * n / threads_;
    }
    error_ = nullptr;
    open_ = true;
    ++pass_;
  }
  wake_.notify_all();
  claim_items(0);
  std::unique_lock<std::mutex> lk(m_);
  // A worker that has not woken yet finds the pass closed and sleeps on; the caller waits
  // only for those that hold an item, never for one that has yet to run.
  open_ = false;
  idle_.wait(lk, [this] { return inside_ == 0; });
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void WorkPool::claim_items(int self) {
  // Relaxed: the counters only hand out indices; the items' writes reach the caller through
  // m_, which every worker takes to leave the pass.
  for (int k = 0; k < threads_; ++k) {
    Share& share = shares_[(self + k) % threads_];
    for (int i; (i = share.next.fetch_add(1, std::memory_order_relaxed)) < share.end;) {
      try {
        call_(ctx_, i);
      } catch (...) {
        const std::lock_guard<std::mutex> lk(m_);
        if (!error_) error_ = std::current_exception();
        // Skip the items not yet claimed.
        for (int t = 0; t < threads_; ++t)
          shares_[t].next.store(shares_[t].end, std::memory_order_relaxed);
      }
    }
  }
}

void WorkPool::worker(int self) {
  std::uint64_t seen = 0;
  std::unique_lock<std::mutex> lk(m_);
  for (;;) {
    wake_.wait(lk, [&] { return stop_ || (open_ && pass_ != seen); });
    if (stop_) return;
    seen = pass_;
    ++inside_;
    lk.unlock();
    claim_items(self);
    lk.lock();
    if (--inside_ == 0) idle_.notify_one();
  }
}

}  // namespace covsim
