// The players' bodies on the ground (Box2D 2.4): circles on the arena's plane, the buildings'
// footprints and the arena's edge static. A Box2D world keeps contact caches between steps;
// to keep the State the whole truth (a snapshot or a replay's keyframe must step exactly like
// the original) the world is built afresh from the State each tick, stepped once, and read
// back. Each body moves at the velocity its player asks for, capped at the top speed; Box2D
// keeps them out of each other and out of the buildings.
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>

#include "fight/fight_stages.hpp"

namespace kenka::detail {

namespace {

bool player_input_valid(const FlierModel& flier, const PlayerModel& player, const PlayerInput& in) {
  if (!in.workspace_m.allFinite() || !in.walk_m_s.allFinite() || !std::isfinite(in.reel_rate_m_s)) return false;
  if (in.workspace_m.cwiseAbs().maxCoeff() > kWorkspaceHalf_m) return false;
  if (in.walk_m_s.norm() > 2.0 * player.top_speed_m_s) return false;
  return std::abs(in.reel_rate_m_s) <= flier.max_reel_m_s;
}

}  // namespace

void move_players(const Model& model, State& state, const Inputs& inputs, std::vector<FlierInput>& hands,
                  int& rejected) {
  const GroundModel2D& g = model.ground_players;
  const std::size_t n = std::min(g.players.size(), state.players.size());
  std::vector<Vec2> want(n, Vec2::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    PlayerState& p = state.players[i];
    hands[i].reel_rate_m_s = 0.0;
    if (!p.connected || i >= inputs.players.size()) continue;
    const PlayerInput& in = inputs.players[i];
    if (!player_input_valid(model.fliers[i], g.players[i], in)) {
      ++rejected;
      continue;
    }
    p.workspace_m = in.workspace_m;
    hands[i].reel_rate_m_s = in.reel_rate_m_s;
    want[i] = in.walk_m_s;
    const double top = g.players[i].top_speed_m_s;
    if (want[i].norm() > top) want[i] *= top / want[i].norm();
  }

  struct Reach {
    Vec2 x;
    double reach_m;
  };
  std::vector<Reach> bodies_reach;
  bodies_reach.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double speed = std::max(want[i].norm(), state.players[i].v.norm());
    bodies_reach.push_back({state.players[i].x, g.players[i].radius_m + speed * model.dt_s + 1.0});
  }

  b2World world(b2Vec2(0.0f, 0.0f));
  // The edge of the arena and the buildings.
  {
    b2BodyDef def;
    b2Body* walls = world.CreateBody(&def);
    const b2Vec2 c[4] = {{static_cast<float>(g.lo.x()), static_cast<float>(g.lo.y())},
                         {static_cast<float>(g.hi.x()), static_cast<float>(g.lo.y())},
                         {static_cast<float>(g.hi.x()), static_cast<float>(g.hi.y())},
                         {static_cast<float>(g.lo.x()), static_cast<float>(g.hi.y())}};
    b2ChainShape edge;
    edge.CreateLoop(c, 4);
    walls->CreateFixture(&edge, 0.0f);
    for (const Obstacle2D& o : g.obstacles) {
      // Only the buildings a player could reach this tick: the world is built every tick, and
      // 3000 buildings in it made a match 16 times slower than real time. One far from every
      // player can make no contact (Box2D pairs only overlapping boxes, 0.1 m fattened).
      const bool near = std::any_of(bodies_reach.begin(), bodies_reach.end(), [&](const Reach& r) {
        const Vec2 gap = (o.lo - r.x).cwiseMax(r.x - o.hi).cwiseMax(Vec2::Zero());
        return gap.norm() <= r.reach_m;
      });
      if (!near) continue;
      b2PolygonShape box;
      const Vec2 centre = 0.5 * (o.lo + o.hi), half = 0.5 * (o.hi - o.lo);
      box.SetAsBox(static_cast<float>(half.x()), static_cast<float>(half.y()),
                   b2Vec2(static_cast<float>(centre.x()), static_cast<float>(centre.y())), 0.0f);
      walls->CreateFixture(&box, 0.0f);
    }
  }
  std::vector<b2Body*> bodies(n, nullptr);
  for (std::size_t i = 0; i < n; ++i) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.fixedRotation = true;
    def.position.Set(static_cast<float>(state.players[i].x.x()), static_cast<float>(state.players[i].x.y()));
    def.linearVelocity.Set(static_cast<float>(want[i].x()), static_cast<float>(want[i].y()));
    bodies[i] = world.CreateBody(&def);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(g.players[i].radius_m);
    b2FixtureDef fixture;
    fixture.shape = &circle;
    fixture.density =
        static_cast<float>(75.0 / (kPi * g.players[i].radius_m * g.players[i].radius_m));  // a 75 kg person
    fixture.friction = 0.0f;
    bodies[i]->CreateFixture(&fixture);
  }
  // Box2D's recommended iterations (8 velocity, 3 position: the manual's defaults).
  world.Step(static_cast<float>(model.dt_s), 8, 3);
  for (std::size_t i = 0; i < n; ++i) {
    PlayerState& p = state.players[i];
    const b2Vec2 x = bodies[i]->GetPosition(), v = bodies[i]->GetLinearVelocity();
    p.x = Vec2(x.x, x.y);
    p.v = Vec2(v.x, v.y);
    const PlayerModel& pm = g.players[i];
    const double ground = model.ground.height_at(p.x.x(), p.x.y());
    hands[i].hand_target = Vec3(p.x.x(), p.x.y(), ground + pm.shoulder_height_m) + pm.workspace_scale * p.workspace_m;
    hands[i].hand_target.z() = std::max(hands[i].hand_target.z(), ground + 0.05);
  }
}

}  // namespace kenka::detail
