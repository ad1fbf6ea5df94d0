// The client's copy of the world that snapshots are applied to (client/world_view.hpp), built
// once from a real config: the golden replay pocket-chaos's (three players on the pocket arena).
// Each input applies its snapshot to a copy, so that one input's outcome never depends on the
// inputs before it.
#pragma once

#include <string>

#include "client/world_view.hpp"
#include "kenka/aero_table.hpp"
#include "kenka/replay.hpp"
#include "tests/fuzz/fuzz_support.hpp"

#ifndef KENKA_FUZZ_SOURCE
#error "KENKA_FUZZ_SOURCE: the source tree (tests/fuzz/CMakeLists.txt defines it)"
#endif

namespace kenka::fuzz {

inline const std::string& client_config() {
  static const std::string text =
      read_replay(std::string(KENKA_FUZZ_SOURCE) + "/tests/replays/pocket-chaos.kenkarpl").config_text;
  return text;
}

inline const client::WorldView& client_world() {
  static const AeroTable aero = AeroTable::load(assets() + "/aero/flat_kite.aero");
  static const client::WorldView view(client_config(), aero);
  return view;
}

}  // namespace kenka::fuzz
