// Where the time of a step goes, for the benchmarks. The core never reads a clock: a benchmark
// installs a profile with its own clock function, and step() charges the time between its
// stage boundaries to the stage that just ran. Nothing it measures feeds back into the state.
#pragma once

#include <array>

namespace kenka {

enum class Stage : int { Wind, Players, Fliers, Contacts, GroundAndFinish, CutsAndRules, Count };
constexpr const char* kStageNames[] = {"wind", "players", "fliers", "contacts", "ground_finish", "cuts_rules"};

struct StageProfile {
  double (*now_s)() = nullptr;  // the benchmark's clock
  std::array<double, static_cast<int>(Stage::Count)> seconds{};
};

// Installs `profile` for the steps on this thread (nullptr: none, the default).
void set_stage_profile(StageProfile* profile);

namespace detail {
// Charges the time since the last mark to `stage` (nothing without a profile).
void stage_done(Stage stage);
void stage_start();
}  // namespace detail

}  // namespace kenka
