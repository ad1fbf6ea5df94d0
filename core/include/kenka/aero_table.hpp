// Lift, drag and centre of pressure of a flat kite, from the experimental curves the
// kite paper uses (Okamoto, Fujisawa, Miura, section 3.2, Figs. 3-5; data from Azuma 1992
// and Ito & Komura 1979). The file format is described in assets/aero/README.md.
#pragma once

#include <array>
#include <string>

namespace kenka {

class AeroTable {
 public:
  static constexpr int kCoefRows = 46;  // alpha = 0..45 deg, 1 deg steps
  static constexpr int kCpFirstDeg = 20;
  static constexpr int kCpRows = 71;  // alpha = 20..90 deg

  // Lift coefficient at angle of attack alpha_deg (clamped to [0, 90]) and aspect ratio
  // ar = span / chord. Linear in alpha and in ar between the two measured ratios,
  // extrapolated linearly outside them and never negative. Above 45 deg C_L falls
  // linearly to 0 at 90 deg (the paper, section 3.2).
  double lift(double alpha_deg, double ar) const;
  // Drag coefficient; above 45 deg it keeps its 45 deg value (section 3.2).
  double drag(double alpha_deg, double ar) const;
  // Distance from the leading edge to the centre of pressure as a fraction of the chord;
  // held at its 20 deg value below 20 deg.
  double cp_fraction(double alpha_deg) const;

  double ar_low() const { return ar_low_; }
  double ar_high() const { return ar_high_; }

  // Parses the text of a .aero file; `source` names it in error messages.
  static AeroTable parse(const std::string& text, const std::string& source);
  static AeroTable load(const std::string& path);

 private:
  double coef(const std::array<double, kCoefRows>& low, const std::array<double, kCoefRows>& high, double alpha_deg,
              double ar) const;

  double ar_low_ = 0.68;
  double ar_high_ = 1.48;
  std::array<double, kCoefRows> cl_low_{}, cl_high_{}, cd_low_{}, cd_high_{};
  std::array<double, kCpRows> cp_{};
};

}  // namespace kenka
