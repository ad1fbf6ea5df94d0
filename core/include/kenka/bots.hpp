// Bot players (issue #4), used in-process by `kenka match` and by the bot client later. A bot
// reads only what a player could know: where it stands, its own kite and the pull on its hand,
// where the other kites and their lines are (a flier sees them), and the clock; never the wear
// or the contact bookkeeping. Each is a pure function of what it sees, so a match with bots is
// as deterministic as the core.
#pragma once

#include <cstdint>
#include <string>

#include "kenka/world.hpp"

namespace kenka {

enum class BotKind { Flier, Fighter, Chaos };
// "flier", "fighter", "chaos"; false for anything else.
bool parse_bot_kind(const std::string& name, BotKind& out);
const char* bot_name(BotKind kind);

struct BotSettings {
  double target_elevation_deg = 55.0;  // the flier's
  std::uint64_t seed = 1;              // the chaos bot's
};

// The input of player `player` for the coming tick.
PlayerInput bot_input(BotKind kind, const Model& model, const State& state, int player, const BotSettings& settings);

}  // namespace kenka
