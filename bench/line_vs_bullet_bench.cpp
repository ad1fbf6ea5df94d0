// The line against a peer: Bullet's soft-body rope (btSoftBodyHelpers::CreateRope), same node
// count (101), same time step (1/240 s), same load (its own weight, hung between two fixed
// points 90 m apart with 100 m of line, 9.8 g/m), in double precision both. Reported per step:
// time (the benchmark's own figure) and the largest strain over the run.
#include <BulletSoftBody/btDefaultSoftBodySolver.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>

#include <memory>

#include "kenka/chain.hpp"
#include "kenka/scenario.hpp"

namespace {

constexpr int kSegments = 100;
constexpr double kLength = 100.0, kSpan = 90.0, kHeight = 60.0, kDt = 1.0 / 240.0;
constexpr double kDiameter = 3e-3;  // polyester, 9.75 g/m

void BM_KenkaLine(benchmark::State& bench) {
  kenka::HangingLine spec;
  spec.length_m = kLength;
  spec.span_m = kSpan;
  spec.segments = kSegments;
  spec.height_m = kHeight;
  spec.diameter_m = kDiameter;
  spec.dt_s = kDt;
  spec.substeps = 1;
  const std::string assets = KENKA_BENCH_ASSET_DIR;
  kenka::HangingFlight h = kenka::make_hanging_line(spec, kenka::load_kite_design(assets + "/kites/rectangle.kite"),
                                                    kenka::AeroTable::load(assets + "/aero/flat_kite.aero"));
  kenka::Flight& f = h.flight;
  const auto& s = f.state.fliers[0];
  kenka::Inputs in;
  in.fliers.push_back({s.hand, 0.0});
  double strain = 0.0;
  for (auto _ : bench) {
    const kenka::StepReport r = kenka::step(f.model, f.state, in, f.workspace);
    strain = std::max(strain, r.max_line_strain);
  }
  bench.counters["max_strain"] = strain;
  bench.counters["mid_sag_m"] = kHeight - f.state.fliers[0].line.x[kSegments / 2].z();
}
BENCHMARK(BM_KenkaLine)->Iterations(4800)->Unit(benchmark::kMicrosecond);

void BM_BulletRope(benchmark::State& bench) {
  const int iterations = static_cast<int>(bench.range(0));
  auto config = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
  auto dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
  auto broadphase = std::make_unique<btDbvtBroadphase>();
  auto solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  auto soft_solver = std::make_unique<btDefaultSoftBodySolver>();
  auto world = std::make_unique<btSoftRigidDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                          config.get(), soft_solver.get());
  world->setGravity(btVector3(0, 0, -9.80665));
  btSoftBodyWorldInfo& info = world->getWorldInfo();
  info.m_gravity = btVector3(0, 0, -9.80665);
  info.air_density = 1.225;
  info.m_sparsesdf.Initialize();
  // CreateRope(from, to, res, fixeds): res inner nodes, so res + 2 nodes; both ends fixed.
  btSoftBody* rope =
      btSoftBodyHelpers::CreateRope(info, btVector3(0, 0, kHeight), btVector3(kSpan, 0, kHeight), kSegments - 1, 1 | 2);
  rope->m_cfg.piterations = iterations;
  rope->m_materials[0]->m_kLST = 1.0;
  const double line_mass = 1380.0 * 3.14159265358979 * 0.25 * kDiameter * kDiameter * kLength;
  rope->setTotalMass(line_mass);
  rope->setMass(0, 0);
  rope->setMass(rope->m_nodes.size() - 1, 0);
  // 100 m of line over the 90 m span: set each link's rest length and its cached square.
  // updateConstants() resets them to the current, straight spacing, and the first step runs it
  // when m_bUpdateRtCst is set; so run it now and clear the flag first.
  rope->updateConstants();
  rope->m_bUpdateRtCst = false;
  for (int i = 0; i < rope->m_links.size(); ++i) {
    rope->m_links[i].m_rl = kLength / kSegments;
    rope->m_links[i].m_c1 = rope->m_links[i].m_rl * rope->m_links[i].m_rl;
  }
  rope->updateLinkConstants();
  rope->setActivationState(DISABLE_DEACTIVATION);
  world->addSoftBody(rope);
  double strain = 0.0;
  for (auto _ : bench) {
    world->stepSimulation(kDt, 0);  // maxSubSteps 0: exactly one step of kDt
    for (int i = 0; i < rope->m_links.size(); ++i) {
      const auto& l = rope->m_links[i];
      strain = std::max(strain, static_cast<double>((l.m_n[1]->m_x - l.m_n[0]->m_x).length() / l.m_rl - 1.0));
    }
  }
  bench.counters["max_strain"] = strain;
  bench.counters["mid_sag_m"] = kHeight - rope->m_nodes[kSegments / 2].m_x.z();
  bench.counters["nodes"] = rope->m_nodes.size();
  world->removeSoftBody(rope);
  delete rope;
}
BENCHMARK(BM_BulletRope)->Arg(1)->Arg(10)->Arg(100)->Iterations(4800)->Unit(benchmark::kMicrosecond);

}  // namespace
