// The snapshot codec as the client decodes it (issue #34): a kenka_net_Snapshot made from the
// fuzz bytes (snapshot_bytes.hpp: what DDS guarantees of a delivered sample holds, the rest is
// as the bytes say), decoded by decode_snapshot for a match of 0 to 16 players (the first
// byte), counted by snapshot_payload_bytes, and applied to a copy of a real client's world
// (WorldView::apply, then kite_at for every player). A NetError from decode_snapshot, or the
// reason WorldView::apply returns, is the snapshot refused, a correct outcome; anything else is
// a finding.
#include <cstddef>
#include <cstdint>

#include "client/world_view.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/snapshot_codec.hpp"
#include "tests/fuzz/client_world.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/snapshot_bytes.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  kenka::fuzz::use_source_assets();
  (void)kenka::fuzz::client_world();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kenka;
  fuzz::Reader r(data, size);
  const int players = r.take<std::uint8_t>() % 17;
  fuzz::OwnedSnapshot o;
  fuzz::read_snapshot(r, o);
  const Vec3 origin = net::quantisation_origin(fuzz::client_world().config().arena.size_m);
  try {
    const net::SnapshotView v = net::decode_snapshot(o.s, origin, players);
    for (int p = 0; p < players; ++p) (void)v.kite_of(p);
    fuzz::note("decoded for " + std::to_string(players) + " players");
  } catch (const net::NetError& e) {
    fuzz::note(std::string("refused by decode_snapshot: ") + e.what());
  }
  volatile std::size_t bytes = net::snapshot_payload_bytes(o.s);
  (void)bytes;
  client::WorldView view = fuzz::client_world();
  const std::string why = view.apply(o.s);
  if (why.empty()) {
    for (int p = 0; p < view.players(); ++p) (void)view.kite_at(p, static_cast<double>(o.s.tick) - 0.5);
    fuzz::note("applied to the client's world");
  } else {
    fuzz::note("refused by WorldView::apply: " + why);
  }
  return 0;
}
