// The timing of a servo loop: how regular its ticks were.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace kenka::haptics {

struct ServoStats {
  std::uint64_t ticks = 0;
  double seconds = 0.0;         // from the first tick to the last
  double rate_hz = 0.0;         // ticks per second over that time
  double period_mean_ms = 0.0;  // between successive ticks
  double period_p99_ms = 0.0;
  double period_max_ms = 0.0;
  std::uint64_t overruns = 0;  // periods over 1.5 ms
  bool realtime = false;       // ran under SCHED_FIFO
  std::string realtime_note;   // why not, where not
};

// Collects the periods between ticks in a fixed histogram (10 us bins to 50 ms): no allocation
// in the servo thread, p99 to the bin.
class PeriodMeter {
 public:
  void tick(double t_s);
  ServoStats stats() const;
  void reset() { *this = PeriodMeter{}; }

 private:
  static constexpr int kBins = 5000;
  static constexpr double kBin_s = 1e-5;
  std::array<std::uint32_t, kBins + 1> bins_{};
  std::uint64_t ticks_ = 0, overruns_ = 0;
  double first_s_ = 0.0, last_s_ = 0.0, max_s_ = 0.0;
};

}  // namespace kenka::haptics
