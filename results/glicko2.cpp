#include "results/glicko2.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kenka::results {

namespace {

constexpr double kScale = 173.7178;  // Glicko-2's scale: 400 / ln 10
constexpr double kPi = 3.14159265358979323846;

double g(double phi) {
  return 1.0 / std::sqrt(1.0 + 3.0 * phi * phi / (kPi * kPi));
}

double expected(double mu, double mu_j, double phi_j) {
  return 1.0 / (1.0 + std::exp(-g(phi_j) * (mu - mu_j)));
}

// Step 5: the new volatility, by the Illinois algorithm on f(x) = 0.
double new_volatility(double sigma, double phi, double v, double delta, const Glicko2Settings& s) {
  const double a = std::log(sigma * sigma);
  const double tau2 = s.tau * s.tau;
  const auto f = [&](double x) {
    const double ex = std::exp(x);
    const double d = phi * phi + v + ex;
    return ex * (delta * delta - phi * phi - v - ex) / (2.0 * d * d) - (x - a) / tau2;
  };
  double A = a, B;
  if (delta * delta > phi * phi + v) {
    B = std::log(delta * delta - phi * phi - v);
  } else {
    int k = 1;
    while (f(a - k * s.tau) < 0.0) ++k;
    B = a - k * s.tau;
  }
  double fA = f(A), fB = f(B);
  for (int i = 0; i < 200 && std::abs(B - A) > s.epsilon; ++i) {
    const double C = A + (A - B) * fA / (fB - fA);
    const double fC = f(C);
    if (fC * fB <= 0.0) {
      A = B;
      fA = fB;
    } else {
      fA /= 2.0;
    }
    B = C;
    fB = fC;
  }
  return std::exp(A / 2.0);
}

}  // namespace

Rating rate(const Rating& before, const std::vector<Game>& games, const Glicko2Settings& s) {
  // Step 2: onto Glicko-2's scale.
  const double mu = (before.rating - 1500.0) / kScale;
  const double phi = before.deviation / kScale;
  const double sigma = before.volatility;
  if (games.empty()) {
    // Step 6 alone: the rating stays, its deviation grows.
    Rating r = before;
    r.deviation = std::min(s.max_deviation, kScale * std::sqrt(phi * phi + sigma * sigma));
    return r;
  }
  // Steps 3 and 4: the estimated variance and improvement.
  double inv_v = 0.0, sum = 0.0;
  for (const Game& gm : games) {
    const double mu_j = (gm.opponent.rating - 1500.0) / kScale;
    const double phi_j = gm.opponent.deviation / kScale;
    const double e = expected(mu, mu_j, phi_j);
    inv_v += g(phi_j) * g(phi_j) * e * (1.0 - e);
    sum += g(phi_j) * (gm.score - e);
  }
  const double v = 1.0 / inv_v;
  const double delta = v * sum;
  // Steps 5 to 7.
  const double sigma_new = new_volatility(sigma, phi, v, delta, s);
  const double phi_star = std::sqrt(phi * phi + sigma_new * sigma_new);
  const double phi_new = 1.0 / std::sqrt(1.0 / (phi_star * phi_star) + 1.0 / v);
  const double mu_new = mu + phi_new * phi_new * sum;
  // Step 8: back to the Glicko scale.
  return Rating{kScale * mu_new + 1500.0, std::min(s.max_deviation, kScale * phi_new), sigma_new};
}

std::vector<Rating> rate_match(const std::vector<Rating>& before, const std::vector<int>& places,
                               const Glicko2Settings& s) {
  if (before.size() != places.size()) throw std::invalid_argument("rate_match: a place for each player");
  std::vector<Rating> after;
  after.reserve(before.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    std::vector<Game> games;
    for (std::size_t j = 0; j < before.size(); ++j) {
      if (j == i) continue;
      const double score = places[i] < places[j] ? 1.0 : places[i] == places[j] ? 0.5 : 0.0;
      games.push_back(Game{before[j], score});
    }
    after.push_back(rate(before[i], games, s));
  }
  return after;
}

}  // namespace kenka::results
