#include "kenka/stage_profile.hpp"

namespace kenka {

namespace {
thread_local StageProfile* g_profile = nullptr;
thread_local double g_last = 0.0;
}  // namespace

void set_stage_profile(StageProfile* profile) {
  g_profile = profile;
}

namespace detail {

void stage_start() {
  if (g_profile && g_profile->now_s) g_last = g_profile->now_s();
}

void stage_done(Stage stage) {
  if (!g_profile || !g_profile->now_s) return;
  const double t = g_profile->now_s();
  g_profile->seconds[static_cast<int>(stage)] += t - g_last;
  g_last = t;
}

}  // namespace detail
}  // namespace kenka
