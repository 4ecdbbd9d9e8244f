#include "covsim/core/work_pool.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

namespace covsim {

namespace {
int checked(int threads) {
  if (threads < 1) throw std::invalid_argument("work pool: threads must be >= 1");
  return threads;
}

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Polls done() for up to ns nanoseconds; true if it came true. It yields between rounds of
// polls, so that a thread waiting for this core (another run of a sweep, or this pass's other
// thread) gets it at once.
template <class Done>
bool spin_until(std::int64_t ns, Done done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::nanoseconds(ns);
  for (;;) {
    for (int k = 0; k < 64; ++k) {
      if (done()) return true;
      cpu_relax();
    }
    if (std::chrono::steady_clock::now() >= until) return done();
    std::this_thread::yield();
  }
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
      stopping_.store(true);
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
    stopping_.store(true);
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkPool::run_items(int n, Call call, void* ctx) {
  if (n <= 0) return;
  if (workers_.empty() || n == 1 || solo_passes_ > 0) {
    if (solo_passes_ > 0) --solo_passes_;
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
    open_pass_.store(pass_);
  }
  wake_.notify_all();
  const int own = claim_items(0);
  {
    // A worker that has not joined yet finds the pass closed and waits for the next; the
    // caller waits only for those that hold an item, never for one that has yet to run.
    const std::lock_guard<std::mutex> lk(m_);
    open_ = false;
    open_pass_.store(0);
  }
  spin_until(kCallerSpinNs, [this] { return inside_.load() == 0; });
  std::unique_lock<std::mutex> lk(m_);
  idle_.wait(lk, [this] { return inside_.load() == 0; });
  // The workers did (almost) nothing: their cores are busy with other processes. The next
  // passes run on this thread alone, which then keeps the maps in its own cache and waits for
  // nobody; the workers are asked again after kSoloPasses.
  if (8 * own >= 7 * n) solo_passes_ = kSoloPasses;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

int WorkPool::claim_items(int self) {
  int ran = 0;
  // Relaxed: the counters only hand out indices; the items' writes reach the caller through
  // m_, which every worker takes to leave the pass.
  for (int k = 0; k < threads_; ++k) {
    Share& share = shares_[(self + k) % threads_];
    for (int i; (i = share.next.fetch_add(1, std::memory_order_relaxed)) < share.end;) {
      ++ran;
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
  return ran;
}

void WorkPool::worker(int self) {
  std::uint64_t seen = 0;
  for (;;) {
    // The next pass usually opens within the spin: joined without a wake-up.
    spin_until(kWorkerSpinNs, [&] {
      const std::uint64_t p = open_pass_.load();
      return stopping_.load() || (p != 0 && p != seen);
    });
    std::unique_lock<std::mutex> lk(m_);
    wake_.wait(lk, [&] { return stop_ || (open_ && pass_ != seen); });
    if (stop_) return;
    seen = pass_;
    inside_.fetch_add(1);
    lk.unlock();
    claim_items(self);
    lk.lock();
    if (inside_.fetch_sub(1) == 1) idle_.notify_one();
  }
}

}  // namespace covsim
