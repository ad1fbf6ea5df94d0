#include "kenka/haptics/servo_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cerrno>
#include <cstring>

namespace kenka::haptics {

namespace {
double seconds_between(const timespec& a, const timespec& b) {
  return static_cast<double>(b.tv_sec - a.tv_sec) + 1e-9 * static_cast<double>(b.tv_nsec - a.tv_nsec);
}
void advance(timespec& t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}
bool before(const timespec& a, const timespec& b) {
  return a.tv_sec < b.tv_sec || (a.tv_sec == b.tv_sec && a.tv_nsec < b.tv_nsec);
}
}  // namespace

void ServoThread::start(Tick tick, double period_s, int rt_priority) {
  stop();
  stop_.store(false);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    meter_.reset();
    realtime_ = false;
    note_.clear();
  }
  thread_ = std::thread([this, tick = std::move(tick), period_s, rt_priority] { run(tick, period_s, rt_priority); });
}

void ServoThread::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

ServoStats ServoThread::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  ServoStats s = meter_.stats();
  s.realtime = realtime_;
  s.realtime_note = note_;
  return s;
}

void ServoThread::run(Tick tick, double period_s, int rt_priority) {
  // Real-time priority where permitted (root, CAP_SYS_NICE or an rtprio limit); without it the
  // loop still runs, on absolute deadlines, at normal priority.
  sched_param sp{};
  sp.sched_priority = rt_priority;
  const int rc = rt_priority > 0 ? pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) : EPERM;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    realtime_ = rc == 0;
    if (rc != 0)
      note_ = rt_priority > 0 ? std::string("SCHED_FIFO refused (") + std::strerror(rc) + "): normal priority"
                              : "real-time priority not asked for";
  }
  const long period_ns = static_cast<long>(period_s * 1e9 + 0.5);
  timespec t0{}, next{}, now{};
  clock_gettime(CLOCK_MONOTONIC, &t0);
  next = t0;
  while (!stop_.load(std::memory_order_relaxed)) {
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double t = seconds_between(t0, now);
    tick(t);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      meter_.tick(t);
    }
    advance(next, period_ns);
    clock_gettime(CLOCK_MONOTONIC, &now);
    // Late by more than a period: start the schedule again from now rather than run a burst
    // of ticks back to back (a force loop that bursts renders nothing useful).
    timespec late = next;
    advance(late, period_ns);
    if (before(late, now)) {
      next = now;
      advance(next, period_ns);
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
  }
}

}  // namespace kenka::haptics
