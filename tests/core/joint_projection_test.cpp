// The contacts' joint step (joint_projection.cpp) against a second method: the same linearised
// system (J W J^T) lambda = C of the chains' lengths and their contact, assembled whole and
// solved densely (Eigen's LDLT), its step x <- x - W J^T lambda (Goldenthal et al., "Efficient
// Simulation of Inextensible Cloth", SIGGRAPH 2007, eq. 4). The step's own tridiagonal solves
// and Schur complement must give the same positions; and its segments behave as a rope's.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "kenka/chain.hpp"
#include "kenka/world.hpp"
#include "step/stages.hpp"

namespace kenka {
namespace {

// Two fliers whose lines are cut: each holds a remnant from its hand (node 0, held) to a free
// end, scratch slot 1. Nodes move across the chain at w_normal and along it at w_tangent.
struct TwoChains {
  Model model;
  State state;
  std::vector<detail::FlierScratch> scratch;
  detail::ContactWork work;
  TwoChains(const std::vector<Vec3>& a, const std::vector<Vec3>& b, double rest_scale) {
    model.fliers.resize(2);
    state.fliers.resize(2);
    scratch.resize(2);
    for (int f = 0; f < 2; ++f) {
      const std::vector<Vec3>& x = f == 0 ? a : b;
      FlierState& fs = state.fliers[f];
      fs.line_cut = true;
      ChainState& c = fs.remnant;
      c.x = x;
      c.v.assign(x.size(), Vec3::Zero());
      c.material_m.assign(x.size(), 0.0);
      c.tension_n.assign(x.size() - 1, 0.0);
      for (std::size_t i = 0; i + 1 < x.size(); ++i) c.rest_m.push_back(rest_scale * (x[i + 1] - x[i]).norm());
      scratch[f].chains.resize(2);
      detail::ChainScratch& cs = scratch[f].chains[1];
      cs.w_normal.assign(x.size(), 0.0);
      cs.w_tangent.assign(x.size(), 0.0);
      cs.tangent.assign(x.size(), Vec3::Zero());
      cs.impulse_sum.assign(x.size() - 1, 0.0);
      cs.x_prev = x;
      for (std::size_t j = 1; j < x.size(); ++j) {
        // Drag makes a node lighter to move along the chain than across it (integrate.cpp).
        cs.w_normal[j] = 50.0 + 10.0 * static_cast<double>(j);
        cs.w_tangent[j] = 80.0 + 5.0 * static_cast<double>(j);
        const std::size_t k = std::min(j, x.size() - 2);
        cs.tangent[j] = (x[k + 1] - x[k]).normalized();
      }
    }
  }
  ChainState& chain(int f) { return state.fliers[f].remnant; }
};

Eigen::Matrix3d node_w(const detail::ChainScratch& cs, int j) {
  const Vec3& t = cs.tangent[j];
  return cs.w_normal[j] * Eigen::Matrix3d::Identity() + (cs.w_tangent[j] - cs.w_normal[j]) * t * t.transpose();
}

TEST(JointProjection, TakesTheStepOfTheWholeSystemSolvedDensely) {
  // a along x and b along y, five segments each, bent a little out of line and stretched
  // 0.5 %; b's segment 2 crosses a's segment 2 1 mm on the wrong side of it (the hook says b
  // is above a by the radii, 1 mm).
  std::vector<Vec3> a, b;
  for (int j = 0; j <= 5; ++j) {
    a.emplace_back(-2.5 + j, 0.02 * std::sin(1.3 * j), 0.01 * std::cos(0.7 * j));
    b.emplace_back(0.015 * std::cos(1.1 * j), -2.4 + j, -0.009 + 0.01 * std::sin(0.9 * j));
  }
  TwoChains w(a, b, 1.0 / 1.005);
  const double t = 0.45, u = 0.55, r_sum = 1e-3;
  const Vec3 n = Vec3::UnitZ();
  const detail::LineTouch touch{0, 1, 2, t, 1, 1, 2, u, n, r_sum};
  const Vec3 pa = (1 - t) * a[2] + t * a[3], pb = (1 - u) * b[2] + u * b[3];
  ASSERT_LT(n.dot(pb - pa) - r_sum, -1e-3) << "the set-up must overlap";

  // The whole system: 12 nodes (36 unknowns), 10 lengths and the contact.
  const int nodes = 12, rows = 11;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, 3 * nodes), W = Eigen::MatrixXd::Zero(3 * nodes, 3 * nodes);
  Eigen::VectorXd C(rows);
  for (int f = 0; f < 2; ++f) {
    const ChainState& c = w.chain(f);
    for (int j = 0; j <= 5; ++j) W.block<3, 3>(3 * (6 * f + j), 3 * (6 * f + j)) = node_w(w.scratch[f].chains[1], j);
    for (int i = 0; i < 5; ++i) {
      const Vec3 g = (c.x[i + 1] - c.x[i]).normalized();
      J.block<1, 3>(5 * f + i, 3 * (6 * f + i)) = -g.transpose();
      J.block<1, 3>(5 * f + i, 3 * (6 * f + i + 1)) = g.transpose();
      C(5 * f + i) = (c.x[i + 1] - c.x[i]).norm() - c.rest_m[i];
    }
  }
  J.block<1, 3>(10, 3 * 2) = -(1 - t) * n.transpose();
  J.block<1, 3>(10, 3 * 3) = -t * n.transpose();
  J.block<1, 3>(10, 3 * (6 + 2)) = (1 - u) * n.transpose();
  J.block<1, 3>(10, 3 * (6 + 3)) = u * n.transpose();
  C(10) = n.dot(pb - pa) - r_sum;
  const Eigen::VectorXd lambda = (J * W * J.transpose()).ldlt().solve(C);
  const Eigen::VectorXd dx = -W * J.transpose() * lambda;
  // The case the comparison is for: every segment pulls and the contact pushes, so that no
  // row leaves the system.
  for (int i = 0; i < 10; ++i) ASSERT_GT(lambda(i), 0.0) << "segment row " << i;
  ASSERT_LT(lambda(10), 0.0);

  const std::vector<std::uint8_t> mask{1, 1};
  detail::project_touching_chains(w.model, w.state, w.scratch, {touch}, mask, w.work);
  double scale = 0.0;
  for (int k = 0; k < 3 * nodes; ++k) scale = std::max(scale, std::abs(dx(k)));
  for (int f = 0; f < 2; ++f) {
    for (int j = 0; j <= 5; ++j) {
      const Vec3 expected = (f == 0 ? a : b)[j] + dx.segment<3>(3 * (6 * f + j));
      EXPECT_LT((w.chain(f).x[j] - expected).norm(), 1e-9 * scale) << "chain " << f << " node " << j;
    }
  }
  // And what the multipliers pulled is kept for the tensions and the next rounds.
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(w.scratch[0].chains[1].impulse_sum[i], lambda(i), 1e-9 * lambda(i));
}

TEST(JointProjection, ASlackSegmentTheStepWouldStretchPullsLikeTheRest) {
  // a's segment 1 rises at 30 degrees to the node the contact presses down, and is 0.2 % short
  // of its length: slack, out of the system at first. The press would stretch it by half its
  // depth (8 mm) unless it joins the system, as a rope's slack is taken up before it pulls.
  std::vector<Vec3> a = {{-2.0, 0, 0}, {-1.0, 0, 0}, {-0.134, 0, -0.5}, {0.866, 0, -0.5}, {1.866, 0, -0.5}};
  std::vector<Vec3> b = {{0.1, -2, -0.51}, {0.1, -1, -0.51}, {0.1, 0, -0.51}, {0.1, 1, -0.51}, {0.1, 2, -0.51}};
  TwoChains w(a, b, 1.0);
  w.chain(0).rest_m[1] *= 1.002;
  const double r_sum = 1e-3;
  // b's node 2 lies 1 cm under a's segment 2 near its start, and the hook has b above a.
  const Vec3 n = Vec3::UnitZ();
  const double t = 0.234 / 1.0, u = 1.0;
  const detail::LineTouch touch{0, 1, 2, t, 1, 1, 1, u, n, r_sum};
  const auto gap = [&] {
    const ChainState& ca = w.chain(0);
    const ChainState& cb = w.chain(1);
    return n.dot(((1 - u) * cb.x[1] + u * cb.x[2]) - ((1 - t) * ca.x[2] + t * ca.x[3])) - r_sum;
  };
  ASSERT_LT(gap(), -5e-3);
  const std::vector<std::uint8_t> mask{1, 1};
  detail::project_touching_chains(w.model, w.state, w.scratch, {touch}, mask, w.work);
  // Linearised, so within second-order terms of the 1 cm moved.
  EXPECT_GT(gap(), -1e-5);
  for (int f = 0; f < 2; ++f) {
    EXPECT_LT(max_strain(w.chain(f)), 1e-4) << "chain " << f;
  }
}

TEST(JointProjection, AStepNoMotionCouldTakeIsNotTaken) {
  // a held straight at both ends and stretched 0.5 %: no motion of its nodes shortens it, and
  // its system is singular to rounding. b touches it. The step would throw a's nodes about;
  // it is not taken, and nothing moves.
  std::vector<Vec3> a, b;
  for (int j = 0; j <= 4; ++j) {
    a.emplace_back(-2.0 + j, 0.0, 0.0);
    b.emplace_back(0.3, -2.0 + j, -0.0005);
  }
  TwoChains w(a, b, 1.0 / 1.005);
  w.scratch[0].chains[1].w_normal[4] = w.scratch[0].chains[1].w_tangent[4] = 0.0;
  const detail::LineTouch touch{0, 1, 2, 0.3, 1, 1, 2, 0.0, Vec3::UnitZ(), 1e-3};
  const std::vector<std::uint8_t> mask{1, 1};
  detail::project_touching_chains(w.model, w.state, w.scratch, {touch}, mask, w.work);
  for (int j = 0; j <= 4; ++j) {
    EXPECT_EQ(w.chain(0).x[j], a[j]) << "node " << j;
    EXPECT_EQ(w.chain(1).x[j], b[j]) << "node " << j;
  }
}

}  // namespace
}  // namespace kenka
