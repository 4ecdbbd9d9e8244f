// A small set of worker threads for the footprint passes. Sweeps run many processes on one
// machine, so a thread of a pass is often descheduled: items are claimed one at a time, so
// that the threads that do run do the work; the caller waits only for items already begun,
// never for a thread to start; and idle threads block, so that they leave their core to the
// other processes. Passes come every 100-200 us and a wake-up through the kernel costs tens of
// us on a virtual machine, so a thread first spins for a short while (kWorkerSpinNs, pausing) on
// the next pass (a worker) or on the last item's end (the caller), yielding between polls, before
// it blocks. When the workers ran almost none of a pass's items (their cores are busy), the
// caller runs the next kSoloPasses passes alone before it asks them again.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace covsim {

class WorkPool {
 public:
  /// `threads` >= 1 counts the calling thread: the pool starts threads - 1 workers.
  explicit WorkPool(int threads);
  /// Stops and joins the workers.
  ~WorkPool();
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;

  int threads() const { return threads_; }

  /// How long an idle worker polls for the next pass, and the caller for the pass's last
  /// items, before they block (ns).
  static constexpr std::int64_t kWorkerSpinNs = 10'000;
  static constexpr std::int64_t kCallerSpinNs = 5'000;
  /// Passes the caller runs alone after one where the workers ran at most 1/8 of the items.
  static constexpr int kSoloPasses = 8;

  /// Calls item(i) once for each i in [0, n), on the calling thread and the workers, and
  /// returns when every call has returned. Items run in no particular order, so each must
  /// write its own data. If an item throws, items not yet started are skipped and the first
  /// exception is rethrown here. One pass at a time, and not from inside an item.
  template <class F>
  void run(int n, F&& item) {
    using Item = std::remove_reference_t<F>;
    run_items(
        n, [](void* f, int i) { (*static_cast<Item*>(f))(i); },
        const_cast<void*>(static_cast<const void*>(&item)));
  }

 private:
  using Call = void (*)(void*, int);
  void run_items(int n, Call call, void* ctx);
  void worker(int self);
  /// Runs items until none is left; returns how many it ran.
  int claim_items(int self);

  // Thread t's share of a pass's items, [next, end): it starts on its own share, so that on
  // a quiet machine each thread gets the same items pass after pass (their cache lines stay
  // in its cache), and then takes what is left of the others' shares.
  struct alignas(64) Share {
    std::atomic<int> next{0};
    int end = 0;
  };

  int threads_;
  std::mutex m_;
  std::condition_variable wake_;  ///< a pass has opened, or the pool stops
  std::condition_variable idle_;  ///< the last worker has left the pass
  // The pass, set by run_items while no worker is inside one; workers read it once inside.
  Call call_ = nullptr;
  void* ctx_ = nullptr;
  std::unique_ptr<Share[]> shares_;  ///< one per thread, the caller's first
  std::uint64_t pass_ = 0;           ///< counts passes, so that a worker joins each at most once
  bool open_ = false;                ///< workers may still join the pass
  // Written under m_; also read without it by the spinning threads.
  std::atomic<std::uint64_t> open_pass_{0};  ///< pass_ while open_, else 0
  std::atomic<int> inside_{0};               ///< workers inside the pass
  std::atomic<bool> stopping_{false};
  bool stop_ = false;
  int solo_passes_ = 0;  ///< passes still to run on the caller alone (caller's thread only)
  std::exception_ptr error_;
  std::vector<std::thread> workers_;
};

}  // namespace covsim
