#include "platform/parallel_chunks.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace kenka::detail {

namespace {

// A wind step makes about a hundred parallel loops back to back, and waking a sleeping thread
// through the kernel costs tens of microseconds (more in a virtual machine), as much as a small
// loop's work: so a helper first spins a while (about 50 us) on the job counter, and sleeps on
// the condition variable only then.
constexpr int kSpins = 20000;

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Helper threads that take part in the job open when they wake. The caller opens a job, does
// its own part, closes it and waits only for the helpers inside it: one that wakes after the
// close finds none and goes back to wait, so a helper the kernel has not run yet (on a busy
// machine) never holds the caller up.
class Pool {
 public:
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
      generation_.fetch_add(1);
    }
    start_.notify_all();
    for (auto& t : workers_) t.join();
  }

  void run(int threads, const std::function<void(int)>& fn) {
    std::lock_guard<std::mutex> one_job_at_a_time(caller_);
    {
      std::lock_guard<std::mutex> lock(m_);
      while (static_cast<int>(workers_.size()) < threads - 1) {
        const int index = static_cast<int>(workers_.size()) + 1;
        workers_.emplace_back([this, index, seen = generation_.load()] { serve(index, seen); });
      }
      limit_.store(threads);
      job_.store(&fn);
      generation_.fetch_add(1);
    }
    start_.notify_all();
    fn(0);
    // Close the job, then wait for whoever is in it. A helper counts itself in before it looks
    // for the job (both sequentially consistent): either it is counted here, or it finds the
    // job closed.
    job_.store(nullptr);
    for (int spin = 0; active_.load() != 0; ++spin) {
      if (spin < kSpins) {
        relax();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  // `seen`: the generation when the thread was made, so a job opened before it first looks is
  // not missed.
  void serve(int index, std::uint64_t seen) {
    for (;;) {
      for (int spin = 0; spin < kSpins && generation_.load() == seen; ++spin) relax();
      if (generation_.load() == seen) {
        std::unique_lock<std::mutex> lock(m_);
        start_.wait(lock, [&] { return generation_.load() != seen; });
      }
      seen = generation_.load();
      {
        std::lock_guard<std::mutex> lock(m_);
        if (stop_) return;
      }
      if (index >= limit_.load()) continue;
      active_.fetch_add(1);
      if (const std::function<void(int)>* job = job_.load()) (*job)(index);
      active_.fetch_sub(1);
    }
  }

  std::mutex caller_, m_;
  std::condition_variable start_;
  std::vector<std::thread> workers_;
  std::atomic<const std::function<void(int)>*> job_{nullptr};
  std::atomic<int> limit_{0};   // threads the open job asked for, the caller included
  std::atomic<int> active_{0};  // helpers inside a job
  std::atomic<std::uint64_t> generation_{0};
  bool stop_ = false;  // guarded by m_
};

}  // namespace

void run_on_threads(int threads, const std::function<void(int)>& fn) {
  if (threads <= 1) {
    fn(0);
    return;
  }
  static Pool pool;
  pool.run(threads, fn);
}

}  // namespace kenka::detail
