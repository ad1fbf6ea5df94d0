// A periodic thread for devices that have no scheduler of their own (the simulated device): runs
// a function every `period_s` on absolute deadlines of the monotonic clock, under SCHED_FIFO
// where the process may, and skips missed deadlines rather than bursting to catch up.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "kenka/haptics/servo_stats.hpp"

namespace kenka::haptics {

class ServoThread {
 public:
  // `tick` gets the time since start (s).
  using Tick = std::function<void(double t_s)>;
  ServoThread() = default;
  ~ServoThread() { stop(); }
  ServoThread(const ServoThread&) = delete;
  ServoThread& operator=(const ServoThread&) = delete;

  void start(Tick tick, double period_s = 1e-3, int rt_priority = 80);
  void stop();
  bool running() const { return thread_.joinable(); }
  ServoStats stats() const;

 private:
  void run(Tick tick, double period_s, int rt_priority);
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;  // guards meter_ and the notes (read by stats() from other threads)
  PeriodMeter meter_;
  bool realtime_ = false;
  std::string note_;
};

}  // namespace kenka::haptics
