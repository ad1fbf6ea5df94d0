#include "contact/kite_contacts.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>

#include "contact/contact_geometry.hpp"
#include "flier/flier_stages.hpp"
#include "platform/wide_kernels.hpp"

namespace kenka::detail {

namespace {

// The kite's box and its pose in the world.
fcl::Boxd kite_shape(const KiteModel& km, const KiteBodyState& kite, double thickness, fcl::Transform3d& pose) {
  Vec3 centre, size;
  kite_box(km, thickness, centre, size);
  pose = fcl::Transform3d::Identity();
  pose.linear() = kite.q.toRotationMatrix();
  pose.translation() = kite.x + kite.q * centre;
  return fcl::Boxd(size);
}

fcl::Transform3d capsule_pose(const Vec3& a, const Vec3& b) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = 0.5 * (a + b);
  const Vec3 d = b - a;
  if (d.norm() > 1e-12) tf.linear() = Quat::FromTwoVectors(Vec3::UnitZ(), d).toRotationMatrix();
  return tf;
}

// A kite contact found deep (a line lying on the ground under a kite that lies there too, a
// kite that fell onto a line) is pushed out over several substeps, at most this fast: a
// position correction is a velocity of depth / h, and a few centimetres in a substep of 0.1 ms
// would throw the line at hundreds of metres a second. A kite's fastest dive, for the scale.
constexpr double kMaxPushSpeed_m_s = 10.0;

// One side of a kite contact: a kite (immovable when held) or a segment of a line or tail,
// moved by position corrections through its inverse masses (as in section 2).
struct Body {
  // a kite
  const KiteModel* km = nullptr;
  KiteBodyState* kite = nullptr;
  KiteScratch* ks = nullptr;
  bool held = false;
  // or a segment, at parameter tt
  Vec3* a = nullptr;
  Vec3* b = nullptr;
  double w0 = 0.0, w1 = 0.0, tt = 0.0;
  Vec3 a_before = Vec3::Zero(), b_before = Vec3::Zero();
  // The pose when FCL was asked: its contact points are where the material was then.
  Vec3 x_asked = Vec3::Zero();
  Quat q_asked = Quat::Identity();
  Vec3 a_asked = Vec3::Zero(), b_asked = Vec3::Zero();

  // Where the material point that was at p when asked is now, and where it was at the start of
  // the substep.
  Vec3 point(const Vec3& p) const {
    if (!kite) return (1.0 - tt) * *a + tt * *b;
    return kite->x + kite->q * (q_asked.conjugate() * (p - x_asked));
  }
  Vec3 point_asked(const Vec3& p) const { return kite ? p : (1.0 - tt) * a_asked + tt * b_asked; }
  Vec3 point_before(const Vec3& p) const {
    if (!kite) return (1.0 - tt) * a_before + tt * b_before;
    return ks->x_prev + ks->q_prev * (q_asked.conjugate() * (p - x_asked));
  }
};

Body kite_body(const Model& model, State& state, std::vector<FlierScratch>& scratch, int flier) {
  Body k;
  k.km = &model.fliers[flier].kite;
  k.kite = &state.fliers[flier].kite;
  k.ks = &scratch[flier].kite;
  k.held = model.fliers[flier].kite_held || k.ks->inv_mass <= 0.0;
  k.x_asked = k.kite->x;
  k.q_asked = k.kite->q;
  return k;
}

Body segment_body(ChainState& c, const ChainScratch& cs, int seg, const Vec3& p) {
  Body s;
  s.a = &c.x[seg];
  s.b = &c.x[seg + 1];
  s.w0 = cs.inv_mass[seg];
  s.w1 = cs.inv_mass[seg + 1];
  const Vec3 d = *s.b - *s.a;
  s.tt = std::clamp((p - *s.a).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
  s.a_before = cs.x_prev[seg];
  s.b_before = cs.x_prev[seg + 1];
  s.a_asked = *s.a;
  s.b_asked = *s.b;
  return s;
}

// How far a unit push along n at p moves the body there (its generalised inverse mass).
double weight(const Body& body, const Vec3& p, const Vec3& n) {
  if (body.kite) {
    if (body.held) return 0.0;
    const Vec3 rn = (p - body.kite->x).cross(n);
    return body.ks->inv_mass + rn.dot(body.ks->inv_inertia_world * rn);
  }
  return (1.0 - body.tt) * (1.0 - body.tt) * body.w0 + body.tt * body.tt * body.w1;
}

// Moves the body at p by the multiplier lambda along n.
void move(Body& body, const Vec3& p, const Vec3& n, double lambda) {
  if (body.kite) {
    if (!body.held) apply_kite_correction(*body.km, *body.kite, *body.ks, p - body.kite->x, lambda * n);
    return;
  }
  *body.a += lambda * (1.0 - body.tt) * body.w0 * n;
  *body.b += lambda * body.tt * body.w1 * n;
}

// Pushes two bodies apart at p by what is left of `depth_asked` along n (from `first` toward `second`), then undoes
// their relative slide there within the friction cone (as in section 2).
void push_apart(Body& first, Body& second, const Vec3& p, const Vec3& n, double depth_asked, double friction,
                double max_push_m) {
  // What is left of the depth after the corrections already made at other points, and no more
  // than max_push_m of it in one substep.
  const double depth = std::min(
      max_push_m,
      depth_asked - ((second.point(p) - second.point_asked(p)) - (first.point(p) - first.point_asked(p))).dot(n));
  if (depth <= 0.0) return;
  const double W = weight(first, p, n) + weight(second, p, n);
  if (W <= 0.0) return;
  const double lambda = depth / W;
  move(first, p, n, -lambda);
  move(second, p, n, lambda);
  Vec3 slide = (second.point(p) - second.point_before(p)) - (first.point(p) - first.point_before(p));
  slide -= slide.dot(n) * n;
  const double slide_m = slide.norm();
  if (slide_m <= 1e-12) return;
  const Vec3 t = slide / slide_m;
  const double Wt = weight(first, p, t) + weight(second, p, t);
  if (Wt <= 0.0) return;
  const double lambda_t = std::min(slide_m / Wt, friction * lambda);
  move(first, p, t, lambda_t);
  move(second, p, t, -lambda_t);
}

}  // namespace

KENKA_CHAIN_CLONES void kites_touch(const Model& model, State& state, std::vector<FlierScratch>& scratch, double h,
                                    bool first_pass, const Broadphase& bp, ContactStats& stats) {
  const ContactModel& cm = model.contacts;
  for (const auto& [ra, rb] : bp.pairs) {
    const Ref A = bp.refs[ra], B = bp.refs[rb];
    if (A.chain >= 0 && B.chain >= 0) continue;
    const Ref& K = A.chain < 0 ? A : B;
    const Ref& O = A.chain < 0 ? B : A;
    Body kite = kite_body(model, state, scratch, K.flier);
    fcl::Transform3d tk;
    const fcl::Boxd box = kite_shape(*kite.km, *kite.kite, cm.kite_thickness_m, tk);
    fcl::CollisionRequestd request(O.chain >= 0 ? 1 : 4, true);
    fcl::CollisionResultd result;
    Body other;
    if (O.chain >= 0) {
      FlierState& fo = state.fliers[O.flier];
      ChainState& c = *chain_of(fo, O.chain);
      const Vec3& a = c.x[O.segment];
      const Vec3& b = c.x[O.segment + 1];
      const fcl::Capsuled cap(radius_of(model, fo, O.flier, O.chain), std::max((b - a).norm(), 1e-6));
      fcl::collide(&box, tk, &cap, capsule_pose(a, b), request, result);
      if (!result.isCollision()) continue;
      other = segment_body(c, scratch[O.flier].chains[O.chain], O.segment, result.getContact(0).pos);
    } else {
      other = kite_body(model, state, scratch, O.flier);
      fcl::Transform3d t2;
      const fcl::Boxd box2 = kite_shape(*other.km, *other.kite, cm.kite_thickness_m, t2);
      fcl::collide(&box, tk, &box2, t2, request, result);
      if (!result.isCollision()) continue;
    }
    // Kite on kite: FCL's contact points of the two boxes (a sail lying on a sail touches at
    // several; one point alone would let it rock), each corrected in turn.
    for (std::size_t c = 0; c < result.numContacts(); ++c) {
      const fcl::Contactd& ct = result.getContact(c);
      if (!(ct.penetration_depth > 0.0)) continue;
      if (first_pass) ++stats.kite_contacts[K.flier];
      stats.moved[K.flier] = stats.moved[O.flier] = 1;
      push_apart(kite, other, ct.pos, ct.normal.normalized(), ct.penetration_depth, cm.kite_friction,
                 kMaxPushSpeed_m_s * h);
    }
  }
}

}  // namespace kenka::detail
