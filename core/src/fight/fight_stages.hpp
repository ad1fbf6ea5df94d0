// The fight's stages: the players' bodies on the ground (Stage::Players), cutting worn lines and
// the rules (Stage::CutsAndRules); each defined in the file it names. Private to core.
#pragma once

#include <vector>

#include "kenka/world.hpp"

namespace kenka::detail {

// ground_players.cpp: the players' bodies on the ground (Box2D), moved by their inputs; the
// hand's goal from the device position. Returns the hands' goals.
void move_players(const Model& model, State& state, const Inputs& inputs, std::vector<FlierInput>& hands,
                  int& rejected);

// cut_lines.cpp: a line breaks where its worn cross-section can no longer carry its tension.
void cut_lines(const Model& model, State& state, std::vector<MatchEvent>& events);
// rules.cpp: kites down, the last one flying, the clock, the score.
void apply_rules(const Model& model, State& state, std::vector<MatchEvent>& events);

}  // namespace kenka::detail
