// The line as the hand feels it between the host's haptic feeds: the paper's beta_F F_spring
// (section 4.2), rendered at the servo rate from a local model of the line's end.
//
// Each feed says the tension T at the hand, the line's stiffness k = E A / L there, the
// direction d from the hand up the line, and (through the input tick it reflects) where the
// stylus was when the host placed the hand. Between feeds the line end is a linear spring about
// that state: pulling the stylus a distance u away from the kite (u = -d . (x - x_ref)) adds
// k u to the tension. The stylus holds the line end through a virtual coupling (a spring K_c in
// series, Colgate, Stanley and Brown 1995): the stiffness displayed is k K_c / (k + K_c) <= K_c,
// and K_c is chosen below Colgate and Schenkel's passivity bound K < 2 b / T (1997), so a stiff
// line cannot make the device active. A new feed is blended in over one feed interval: the force
// does not step at the feed rate.
//
// Units at the device: a metre of stylus moves the hand `world_per_device` metres, and the
// force is beta_F times the tension, so the line's stiffness at the stylus is beta_F s k.
#pragma once

#include "kenka/math.hpp"

namespace kenka::client {

struct LineFeel {
  double force_scale = 0.012;             // beta_F: newtons at the stylus per newton of tension
  double world_per_device = 5.0;          // metres of hand per metre of stylus
  double coupling_stiffness_n_m = 510.0;  // K_c at the stylus
  double blend_s = 1.0 / 60.0;            // a new feed is blended in over this (the feed interval)
};

struct LineFeed {
  double tension_n = 0.0;
  double stiffness_n_m = 0.0;        // of the whole line at the hand, world units
  Vec3 direction = Vec3::UnitZ();    // from the hand up the line
  Vec3 stylus_ref_m = Vec3::Zero();  // where the stylus was for the hand this feed reflects
};

class LineEndModel {
 public:
  explicit LineEndModel(LineFeel feel = {}) : feel_(feel) {}
  // A new feed at `now_s`, with the stylus at `stylus_m` (the blend starts from the force there).
  void refresh(const LineFeed& feed, double now_s, const Vec3& stylus_m);
  // The force on the hand, at the stylus, in the workspace frame (N).
  Vec3 force(const Vec3& stylus_m, double now_s) const;
  // The spring the stylus feels (N/m): the line's, through the coupling.
  double displayed_stiffness_n_m() const;
  bool has_feed() const { return has_; }
  const LineFeel& feel() const { return feel_; }

 private:
  Vec3 model_force(const LineFeed& f, const Vec3& stylus_m) const;
  double shown_stiffness(double line_stiffness_n_m) const;
  LineFeel feel_;
  LineFeed feed_;
  Vec3 jump_ = Vec3::Zero();  // what the new feed would have stepped the force by, blended out
  double since_s_ = 0.0;
  bool has_ = false;
};

}  // namespace kenka::client
