#include "parallel_chunks.hpp"

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

namespace kenka::detail {

namespace {

// Helper threads that wait for a job; each job names how many of them take part.
class Pool {
 public:
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    start_.notify_all();
    for (auto& t : workers_) t.join();
  }

  void run(int threads, const std::function<void(int)>& fn) {
    std::lock_guard<std::mutex> one_job_at_a_time(caller_);
    std::unique_lock<std::mutex> lock(m_);
    while (static_cast<int>(workers_.size()) < threads - 1) {
      const int index = static_cast<int>(workers_.size()) + 1;
      workers_.emplace_back([this, index, seen = generation_] { serve(index, seen); });
    }
    job_ = &fn;
    participants_ = threads;
    pending_ = threads - 1;
    ++generation_;
    lock.unlock();
    start_.notify_all();
    fn(0);
    lock.lock();
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
  }

 private:
  // `seen`: the generation when the thread was made, so a job posted before it first takes
  // the lock is not missed.
  void serve(int index, std::uint64_t seen) {
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (index >= participants_) continue;
      const std::function<void(int)>* job = job_;
      lock.unlock();
      (*job)(index);
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::mutex caller_, m_;
  std::condition_variable start_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* job_ = nullptr;
  int participants_ = 0, pending_ = 0;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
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
