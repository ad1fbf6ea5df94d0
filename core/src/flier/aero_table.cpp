#include "kenka/aero_table.hpp"

#include <algorithm>
#include <cmath>

#include "io/regular_file.hpp"
#include "io/text_file.hpp"
#include "kenka/math.hpp"

namespace kenka {

namespace {

// Linear interpolation in a table sampled every 1 deg from first_deg. A NaN angle (a state gone
// wrong, which the step reports) is read as the first row: it never becomes an index (found by
// the keyframe harness: std::clamp passes a NaN through, and its cast is undefined).
template <std::size_t N>
double sample(const std::array<double, N>& table, double alpha_deg, int first_deg) {
  const double u = clamp_coordinate(alpha_deg - first_deg, 0.0, static_cast<double>(N - 1));
  const auto i = std::min(static_cast<std::size_t>(u), N - 2);
  const double t = u - static_cast<double>(i);
  return table[i] + t * (table[i + 1] - table[i]);
}

}  // namespace

double AeroTable::coef(const std::array<double, kCoefRows>& low, const std::array<double, kCoefRows>& high,
                       double alpha_deg, double ar) const {
  const double lo = sample(low, alpha_deg, 0);
  const double hi = sample(high, alpha_deg, 0);
  // Weight 0 at ar_low returns the ar_low curve (the 2008 reference code had the weights
  // swapped; see shared data README).
  const double t = (ar - ar_low_) / (ar_high_ - ar_low_);
  return std::max(0.0, lo + t * (hi - lo));
}

double AeroTable::lift(double alpha_deg, double ar) const {
  const double a = std::clamp(alpha_deg, 0.0, 90.0);
  if (a <= 45.0) return coef(cl_low_, cl_high_, a, ar);
  return coef(cl_low_, cl_high_, 45.0, ar) * (90.0 - a) / 45.0;
}

double AeroTable::drag(double alpha_deg, double ar) const {
  return coef(cd_low_, cd_high_, std::clamp(alpha_deg, 0.0, 45.0), ar);
}

double AeroTable::cp_fraction(double alpha_deg) const {
  return sample(cp_, std::clamp(alpha_deg, 0.0, 90.0), kCpFirstDeg);
}

AeroTable AeroTable::load(const std::string& path) {
  return parse(detail::read_text_file(path, detail::kMaxAeroFileBytes, "an aerodynamic table"), path);
}

AeroTable AeroTable::parse(const std::string& text, const std::string& source) {
  using detail::fail;
  using detail::parse_number;
  AeroTable t;
  int coef_rows = 0;
  int cp_rows = 0;
  bool have_low = false, have_high = false;
  for (const auto& line : detail::tokenize(text)) {
    const auto& k = line.tokens[0];
    const auto n = line.number;
    auto expect = [&](std::size_t count) {
      if (line.tokens.size() != count + 1) {
        fail(source, n,
             "'" + detail::shown(k) + "' takes " + std::to_string(count) + " values, got " +
                 std::to_string(line.tokens.size() - 1));
      }
    };
    if (k == "ar_low" || k == "ar_high") {
      expect(1);
      const double v = parse_number(line.tokens[1], source, n, k);
      if (v <= 0.0) fail(source, n, k + " must be positive");
      (k == "ar_low" ? t.ar_low_ : t.ar_high_) = v;
      (k == "ar_low" ? have_low : have_high) = true;
    } else if (k == "coef") {
      expect(5);
      const double alpha = parse_number(line.tokens[1], source, n, "alpha");
      if (coef_rows >= kCoefRows || alpha != coef_rows) {
        fail(source, n,
             "coef rows must list alpha = 0, 1, ..., 45 deg in order; expected " + std::to_string(coef_rows) +
                 ", got " + line.tokens[1]);
      }
      double* dest[4] = {&t.cl_low_[coef_rows], &t.cl_high_[coef_rows], &t.cd_low_[coef_rows], &t.cd_high_[coef_rows]};
      for (int c = 0; c < 4; ++c) {
        const double v = parse_number(line.tokens[2 + c], source, n, "coefficient");
        if (v < 0.0 || v > 5.0) fail(source, n, "coefficient " + line.tokens[2 + c] + " outside [0, 5]");
        *dest[c] = v;
      }
      ++coef_rows;
    } else if (k == "cp") {
      expect(2);
      const double alpha = parse_number(line.tokens[1], source, n, "alpha");
      if (cp_rows >= kCpRows || alpha != kCpFirstDeg + cp_rows) {
        fail(source, n,
             "cp rows must list alpha = 20, 21, ..., 90 deg in order; expected " +
                 std::to_string(kCpFirstDeg + cp_rows) + ", got " + line.tokens[1]);
      }
      const double r = parse_number(line.tokens[2], source, n, "cp fraction");
      if (r < 0.0 || r > 1.0) fail(source, n, "cp fraction " + line.tokens[2] + " outside [0, 1]");
      t.cp_[cp_rows++] = r;
    } else {
      fail(source, n, "unknown key '" + detail::shown(k) + "' (expected ar_low, ar_high, coef or cp)");
    }
  }
  if (!have_low || !have_high) fail(source, 0, "missing ar_low or ar_high");
  if (t.ar_high_ <= t.ar_low_) fail(source, 0, "ar_high must be greater than ar_low");
  if (coef_rows != kCoefRows) {
    fail(source, 0, "expected 46 coef rows (alpha 0..45), found " + std::to_string(coef_rows));
  }
  if (cp_rows != kCpRows) {
    fail(source, 0, "expected 71 cp rows (alpha 20..90), found " + std::to_string(cp_rows));
  }
  return t;
}

}  // namespace kenka
