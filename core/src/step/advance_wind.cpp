#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

#include "step/stages.hpp"
#include "step/step_scratch.hpp"

namespace kenka::detail {

namespace {

bool same_floats(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

bool same_wind(const WindGridState& a, const WindGridState& b) {
  return a.steps == b.steps && std::memcmp(&a.time_s, &b.time_s, sizeof a.time_s) == 0 && same_floats(a.u, b.u) &&
         same_floats(a.v, b.v) && same_floats(a.w, b.w) && same_floats(a.pressure, b.pressure);
}

bool same_grid(const WindGridModel& a, const WindGridModel& b) {
  return a.nx == b.nx && a.ny == b.ny && a.nz == b.nz && a.dx_m == b.dx_m && a.origin_m == b.origin_m &&
         a.solid == b.solid && same_floats(a.canopy_drag_per_m, b.canopy_drag_per_m) &&
         a.viscosity_m2_s == b.viscosity_m2_s && a.boundaries.kind == b.boundaries.kind &&
         a.boundaries.lid_velocity_m_s == b.boundaries.lid_velocity_m_s && a.boundaries.no_slip == b.boundaries.no_slip;
}

bool same_inflow(const WindInflow& a, const WindInflow& b) {
  return a.speed_m_s == b.speed_m_s && a.direction_deg == b.direction_deg && a.roughness_m == b.roughness_m &&
         a.reference_height_m == b.reference_height_m && a.blending_height_m == b.blending_height_m &&
         a.gustiness == b.gustiness && a.gust_seed == b.gust_seed;
}

bool same_solver(const WindSolverSettings& a, const WindSolverSettings& b) {
  return a.divergence_tolerance == b.divergence_tolerance && a.max_iterations == b.max_iterations &&
         a.method == b.method && a.advection == b.advection && a.trace == b.trace && a.warm_start == b.warm_start;
}

}  // namespace

// The next wind step, computed on a thread of its own while the ticks before it run
// (WindModel::run_ahead). The wind is one-way coupled (nothing in a tick changes it), so the
// step that will be due is known as soon as the last one is done. It is handed over only if
// everything it was computed from equals what the due step would start from (the grid, the
// inflow, the time step, the solver, and the wind itself to the bit): a state rewound, or
// another state stepped with the same workspace, is stepped in place instead. So the result is
// the same with or without it, to the bit; it only moves the wind off the tick. Owned by the
// step's workspace; its thread is joined when the workspace goes.
// The calling thread to Linux's SCHED_IDLE: it runs when no other thread wants the core, and a
// thread that wakes takes the core from it at once. False where the system refuses.
static bool set_idle_priority() {
  sched_param none{};
  return pthread_setschedparam(pthread_self(), SCHED_IDLE, &none) == 0;
}

class WindAhead {
 public:
  WindAhead() : worker_([this] { serve(); }) {}
  ~WindAhead() {
    {
      std::unique_lock<std::mutex> lock(m_);
      done_.wait(lock, [&] { return !busy_; });
      stop_ = true;
    }
    wake_.notify_one();
    worker_.join();
  }

  void start(const WindModel& w, const WindGridState& from, const WindInflow& inflow, double dt_s) {
    wait();
    if (!same_grid(w.grid, grid_)) grid_ = w.grid;  // a match keeps its grid: copied once
    // The worker starts next_ from it.
    from_ = from;
    inflow_ = inflow;
    dt_s_ = dt_s;
    settings_ = w.solver;
    settings_.threads = std::max(1, w.solver.threads - 1);  // one core is the ticks'
    settings_.measure_divergence = false;
    {
      std::lock_guard<std::mutex> lock(m_);
      busy_ = true;
      have_ = true;
      idle_wanted_ = w.ahead_in_idle_time;
    }
    wake_.notify_one();
  }

  // Moves the step computed ahead into `wind` if it is the step of `wind` due now.
  bool take(const WindModel& w, WindGridState& wind, const WindInflow& inflow, double dt_s) {
    wait();
    if (!have_) return false;
    have_ = false;
    if (!(dt_s == dt_s_ && same_inflow(inflow, inflow_) && same_solver(w.solver, settings_) &&
          same_grid(w.grid, grid_) && same_wind(wind, from_))) {
      return false;
    }
    std::swap(wind, next_);
    return true;
  }

 private:
  void wait() {
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return !busy_; });
  }
  // One thread kept for the life of the workspace, with the wind's caches of its own (workspace_):
  // a new thread a step would build the multigrid hierarchy every time.
  void serve() {
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      wake_.wait(lock, [&] { return busy_ || stop_; });
      if (stop_) return;
      const bool idle = idle_wanted_;
      lock.unlock();
      if (idle && !idle_) idle_ = set_idle_priority();
      next_ = from_;
      wind_step(grid_, next_, inflow_, dt_s_, settings_, workspace_);
      lock.lock();
      busy_ = false;
      done_.notify_one();
    }
  }

  WindGridModel grid_;
  WindGridState from_, next_;
  WindInflow inflow_;
  double dt_s_ = 0.0;
  WindSolverSettings settings_;
  WindWorkspace workspace_;  // the worker's alone
  bool have_ = false;        // a step was started (only the stepping thread reads or writes it)
  std::mutex m_;
  std::condition_variable wake_, done_;
  bool busy_ = false, stop_ = false;  // guarded by m_
  bool idle_wanted_ = false;          // guarded by m_
  bool idle_ = false;                 // the worker's own: it runs in idle time
  std::thread worker_;                // last: started once the members above exist
};

void free_scratch(WindAhead* p) {
  delete p;
}

void advance_wind(const Model& model, State& state, StepScratch& scratch, bool& from_ahead) {
  const WindModel& w = model.wind;
  const int every = std::max(1, w.ticks_per_step);
  if (!w.has_grid || state.tick % static_cast<std::uint64_t>(every) != 0) return;
  const double dt_s = model.dt_s * every;
  const WindInflow inflow = inflow_at(w.inflow, w.schedule, state.wind.time_s);
  auto in_place = [&] {
    WindSolverSettings settings = w.solver;
    settings.measure_divergence = false;  // nobody reads it here
    wind_step(w.grid, state.wind, inflow, dt_s, settings, scratch.wind);
  };
  if (!w.run_ahead || scratch.one_tick) {
    in_place();
    return;
  }
  WindAhead& ahead = scratch.wind_ahead.get();
  from_ahead = ahead.take(w, state.wind, inflow, dt_s);
  if (!from_ahead) in_place();
  // The step due next, from the wind just made and the inflow at its time.
  ahead.start(w, state.wind, inflow_at(w.inflow, w.schedule, state.wind.time_s), dt_s);
}

}  // namespace kenka::detail
