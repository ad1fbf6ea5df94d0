#include "parallel_chunks.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace kenka::detail {

namespace {

// Spins before sleeping: a wind step makes about a hundred parallel loops back to back, and
// waking a sleeping thread through the kernel costs tens of microseconds each time (more in a
// virtual machine), as much as a small loop's work; so both sides first spin a while on the
// atomics (about 50 us), and only then wait on the condition variables.
constexpr int kSpins = 20000;

inline void relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Helper threads that wait for a job; each job names how many of them take part.
class Pool {
 public:
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
      ++generation_;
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
      job_ = &fn;
      participants_ = threads;
      pending_.store(threads - 1);
      generation_.fetch_add(1);
    }
    start_.notify_all();
    fn(0);
    for (int spin = 0; spin < kSpins && pending_.load() != 0; ++spin) relax();
    if (pending_.load() != 0) {
      std::unique_lock<std::mutex> lock(m_);
      done_.wait(lock, [this] { return pending_.load() == 0; });
    }
  }

 private:
  // `seen`: the generation when the thread was made, so a job posted before it first looks is
  // not missed.
  void serve(int index, std::uint64_t seen) {
    for (;;) {
      for (int spin = 0; spin < kSpins && generation_.load() == seen; ++spin) relax();
      const std::function<void(int)>* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(m_);
        start_.wait(lock, [&] { return generation_.load() != seen; });
        if (stop_) return;
        seen = generation_.load();
        if (index >= participants_) continue;
        job = job_;
      }
      (*job)(index);
      if (pending_.fetch_sub(1) == 1) {
        std::lock_guard<std::mutex> lock(m_);
        done_.notify_one();
      }
    }
  }

  std::mutex caller_, m_;
  std::condition_variable start_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* job_ = nullptr;  // guarded by m_
  int participants_ = 0;                           // guarded by m_
  std::atomic<int> pending_{0};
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
