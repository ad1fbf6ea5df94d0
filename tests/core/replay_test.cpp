// Replays (issue #4, docs/replay-format.md): a keyframe is the whole State (it re-serialises
// to the same bytes and hashes the same), a recorded match verifies and seeks to the states it
// had, a tampered input is found at its tick, and cut or corrupt files are refused naming the
// byte offset; an unfinished recording stays readable up to its last chunk.
#include "kenka/replay.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "kenka/asset_error.hpp"
#include "kenka/bots.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

MatchConfig pocket_match() {
  return test::short_match("pocket", {"fighter", "flier"}, 3.0);
}

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("kenka-test-" + name)).string();
}

// Plays the match, recording it; returns the state hash at every tick. `tamper_tick`: the input
// recorded for that tick is not the one played.
std::vector<std::uint64_t> record(const MatchConfig& c, const std::string& path, bool finish = true,
                                  std::uint64_t tamper_tick = ~0ull, ReplayCadence cadence = {120, 120, 60, 2}) {
  Match m = make_match(c, test::aero());
  std::vector<std::uint64_t> hashes{state_hash(m.state)};
  ReplayWriter w(path, c, "pocket", m.state, cadence);
  const BotKind kinds[2] = {BotKind::Fighter, BotKind::Flier};
  while (!m.state.progress.over) {
    Inputs in;
    for (int i = 0; i < 2; ++i) in.players.push_back(bot_input(kinds[i], m.model, m.state, i, BotSettings{}));
    const StepReport r = step(m.model, m.state, in, m.workspace);
    EXPECT_TRUE(r.ok());
    if (m.state.tick - 1 == tamper_tick) in.players[0].walk_m_s += Vec2(0.5, 0.0);
    w.record(in, m.state);
    hashes.push_back(state_hash(m.state));
  }
  if (finish) w.finish();
  return hashes;
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}
void write_bytes(const std::string& path, const std::string& b) {
  std::ofstream(path, std::ios::binary) << b;
}

std::string error_of(const std::string& path) {
  try {
    read_replay(path);
  } catch (const ReplayError& e) {
    return e.what();
  }
  return "";
}

TEST(Replay, AKeyframeIsTheWholeState) {
  Match m = make_match(pocket_match(), test::aero());
  for (int t = 0; t < 240; ++t) {
    Inputs in;
    for (int i = 0; i < 2; ++i) in.players.push_back(bot_input(BotKind::Fighter, m.model, m.state, i, BotSettings{}));
    step(m.model, m.state, in, m.workspace);
  }
  const std::string bytes = serialize_state(m.state);
  const State back = deserialize_state(bytes, "test");
  EXPECT_EQ(state_hash(back), state_hash(m.state));
  EXPECT_EQ(serialize_state(back), bytes);
  // verify's comparison without the bytes made: the same answer as comparing them.
  EXPECT_TRUE(serializes_to(m.state, bytes));
  std::string changed = bytes;
  changed[changed.size() / 2] ^= 1;
  EXPECT_FALSE(serializes_to(m.state, changed));
  EXPECT_FALSE(serializes_to(m.state, bytes.substr(0, bytes.size() - 1)));
  EXPECT_FALSE(serializes_to(m.state, bytes + "x"));
  // And it steps on exactly as the original does.
  Match copy = m;
  copy.state = back;
  Inputs in;
  in.players.resize(2);
  step(m.model, m.state, in, m.workspace);
  step(copy.model, copy.state, in, copy.workspace);
  EXPECT_EQ(state_hash(copy.state), state_hash(m.state));
}

TEST(Replay, AKeyframeWhoseWearSpotsAreOutOfOrderIsRefused) {
  Match m = make_match(pocket_match(), test::aero());
  m.state.fliers[0].wear.put({123456789, 1e-9, 1});
  m.state.fliers[0].wear.put({987654321, 2e-9, 1});
  std::string bytes = serialize_state(m.state);
  EXPECT_EQ(state_hash(deserialize_state(bytes, "test")), state_hash(m.state));
  // The second spot's bin made smaller than the first's (the format is little-endian).
  const std::int64_t second = 987654321, lower = 5;
  const std::string pattern(reinterpret_cast<const char*>(&second), sizeof second);
  const std::size_t at = bytes.find(pattern);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at, sizeof lower, std::string(reinterpret_cast<const char*>(&lower), sizeof lower));
  try {
    deserialize_state(bytes, "kf");
    FAIL() << "an out-of-order wear record was read";
  } catch (const ReplayError& e) {
    EXPECT_NE(std::string(e.what()).find("wear spots are not in order"), std::string::npos) << e.what();
  }
}

TEST(Replay, ARecordedMatchVerifiesAndSeeksToTheStatesItHad) {
  const std::string path = temp("match.kenkarpl");
  const std::vector<std::uint64_t> hashes = record(pocket_match(), path);
  EXPECT_FALSE(std::filesystem::exists(path + ".part"));
  const Replay r = read_replay(path);
  EXPECT_EQ(r.version, kReplayVersion);
  EXPECT_EQ(r.ticks, hashes.size() - 1);
  EXPECT_EQ(r.build, build_id());
  EXPECT_GE(r.keyframes.size(), 3u);  // the start and every 120 ticks here
  // Every other keyframe a delta against the one before (the cadence's full_keyframe_every 2).
  int deltas = 0;
  for (const auto& [tick, k] : r.keyframes) deltas += k.delta ? 1 : 0;
  EXPECT_EQ(deltas, static_cast<int>(r.keyframes.size()) / 2);
  const VerifyResult v = verify_replay(r, test::aero());
  EXPECT_TRUE(v.ok) << "diverged at " << v.first_divergent_tick;
  EXPECT_EQ(v.hashes_checked, r.hashes.size());
  EXPECT_EQ(v.keyframes_checked, r.keyframes.size());
  // Seeks land from whole keyframes (ticks 0 and 240) and from deltas (120, and 360 at the end).
  for (std::uint64_t tick : {0ull, 100ull, 130ull, 250ull, 359ull, static_cast<unsigned long long>(r.ticks)}) {
    const Match m = seek_replay(r, test::aero(), tick);
    EXPECT_EQ(state_hash(m.state), hashes[tick]) << "tick " << tick;
  }
  std::filesystem::remove(path);
}

// A keyframe due while the keyframes so far are over their budget waits for the next interval:
// here the budget is a byte an interval, so only the first (always written) stands, and the
// match still verifies and seeks, from tick 0.
TEST(Replay, KeyframesOverTheirBudgetWaitForTheNextInterval) {
  const std::string path = temp("budget.kenkarpl");
  ReplayCadence cadence{120, 120, 60, 2};
  cadence.keyframe_budget_bytes = 1;
  const std::vector<std::uint64_t> hashes = record(pocket_match(), path, true, ~0ull, cadence);
  const Replay r = read_replay(path);
  ASSERT_EQ(r.keyframes.size(), 1u);
  EXPECT_EQ(r.keyframes.begin()->first, 0u);
  const VerifyResult v = verify_replay(r, test::aero());
  EXPECT_TRUE(v.ok && v.complete);
  EXPECT_EQ(state_hash(seek_replay(r, test::aero(), 300).state), hashes[300]);
  // A budget of half the first keyframe's chunk: the one due at 120 waits (the first alone is
  // over one interval's budget), the one at 240 is written (two intervals' budgets cover it).
  cadence.keyframe_budget_bytes = (r.keyframe_bytes + 1) / 2;
  record(pocket_match(), path, true, ~0ull, cadence);
  const Replay half = read_replay(path);
  EXPECT_EQ(half.keyframes.count(120), 0u);
  EXPECT_EQ(half.keyframes.count(240), 1u);
  EXPECT_TRUE(verify_replay(half, test::aero()).ok);
  std::filesystem::remove(path);
}

TEST(Replay, ATamperedInputIsFoundAtItsTick) {
  const std::string path = temp("tampered.kenkarpl");
  record(pocket_match(), path, true, 150);
  const Replay r = read_replay(path);
  const VerifyResult v = verify_replay(r, test::aero());
  EXPECT_FALSE(v.ok);
  EXPECT_GT(v.first_divergent_tick, 150);
  EXPECT_LE(v.first_divergent_tick, 240);  // the next stored hash
  std::filesystem::remove(path);
}

TEST(Replay, CutOrCorruptFilesAreRefusedNamingTheOffset) {
  const std::string path = temp("bad.kenkarpl");
  record(pocket_match(), path);
  const std::string good = bytes_of(path);
  write_bytes(path, good.substr(0, good.size() - 7));
  EXPECT_NE(error_of(path).find("the file is cut inside a chunk"), std::string::npos) << error_of(path);
  EXPECT_NE(error_of(path).find(": byte "), std::string::npos);
  std::string flipped = good;
  flipped[good.size() / 2] ^= 0x40;
  write_bytes(path, flipped);
  EXPECT_NE(error_of(path).find("checksum mismatch"), std::string::npos) << error_of(path);
  write_bytes(path, "not a replay at all");
  EXPECT_EQ(error_of(path), path + ": byte 0: not a kenka replay (no KENKARPL mark)");
  std::filesystem::remove(path);
}

TEST(Replay, AnUnfinishedRecordingStaysReadable) {
  const std::string path = temp("crashed.kenkarpl");
  const std::vector<std::uint64_t> hashes = record(pocket_match(), path, false);  // no finish(): a crash
  ASSERT_TRUE(std::filesystem::exists(path + ".part"));
  EXPECT_FALSE(std::filesystem::exists(path));
  const Replay r = read_replay(path + ".part");
  // Everything but the inputs still buffered (under one chunk of 60 ticks) is there.
  EXPECT_GT(r.ticks + 60, hashes.size() - 1);
  EXPECT_TRUE(verify_replay(r, test::aero()).ok);
  std::filesystem::remove(path + ".part");
}

}  // namespace
}  // namespace kenka

namespace kenka {
namespace {

// A hosted match has people in it: a player with no bot (the last field empty) and a name
// with spaces must come back from the config text as it went in.
TEST(Replay, TheConfigTextKeepsPeopleAndTheirNames) {
  MatchConfig c = pocket_match();
  c.players[1].bot.clear();
  c.players[1].name = "alice of the river";
  c.players[0].name = "fighter 1";
  std::string arena;
  const MatchConfig back = config_from_text(config_to_text(c, "pocket"), "test", arena);
  ASSERT_EQ(back.players.size(), 2u);
  EXPECT_EQ(back.players[0].bot, "fighter");
  EXPECT_EQ(back.players[0].name, "fighter 1");
  EXPECT_EQ(back.players[1].bot, "");
  EXPECT_EQ(back.players[1].name, "alice of the river");
  EXPECT_EQ(arena, "pocket");
  EXPECT_EQ(config_to_text(back, arena), config_to_text(c, "pocket"));
}

// Issue #35: a config carries each design's own text (the `design` record), and a config read
// back is built from it, not from the asset folder: a design that no folder holds, with every
// byte a text file may have (tabs, a return, a backslash, a control byte in a comment).
TEST(Replay, TheConfigCarriesEachDesignsText) {
  MatchConfig c = pocket_match();
  const std::string own =
      "# mine\t(tab), a back\\slash, a \x01 byte\r\nname nowhere\noutline -0.4 0  0.4 0  0.4 1.2  -0.4 1.2\n"
      "sail_density 0.1\nbridle 0 0.75 0.1\nyaw_damping 0.5\n";
  c.players[1].kite = "nowhere-kite";
  c.players[1].kite_text = own;
  const std::string text = config_to_text(c, "pocket");
  EXPECT_NE(text.find("\ndesign nowhere-kite "), std::string::npos);
  EXPECT_NE(text.find("\ndesign rectangle "), std::string::npos) << "the asset's design is carried too";
  std::string arena;
  const MatchConfig back = config_from_text(text, "test", arena);
  EXPECT_EQ(back.players[1].kite_text, own);
  EXPECT_EQ(config_to_text(back, arena), text);
  // The match is built from the carried text: the nowhere kite's 0.8 m span.
  const Match m = make_match(back, test::aero());
  EXPECT_NEAR(m.model.fliers[1].kite.span_m, 0.8, 1e-9);
  // What a hostile config may say of a design is refused, naming the line.
  const auto refused = [&](const std::string& from, const std::string& to) {
    std::string bad = text;
    const std::size_t at = bad.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    bad.replace(at, from.size(), to);
    try {
      config_from_text(bad, "test", arena);
    } catch (const ReplayError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused("# mine", "# mune").find("does not match its hash"), std::string::npos);
  EXPECT_NE(refused("\\t(tab)", "\\q(tab)").find("holds an escape"), std::string::npos);
  EXPECT_NE(refused("design nowhere-kite", "design ../etc/passwd").find("is not an asset's name"), std::string::npos);
  EXPECT_NE(refused("design nowhere-kite ", "design nowhere-kite  ").find("one space apart"), std::string::npos);
  const std::size_t d = text.find("design rectangle");
  std::string twice = text;
  twice.insert(d, text.substr(d, text.find('\n', d) - d + 1));
  EXPECT_THROW(config_from_text(twice, "test", arena), ReplayError);
  // A design the loader refuses is refused here, before any match is built.
  MatchConfig broken = c;
  broken.players[1].kite_text = "name x\noutline 0 0 1 0\n";
  EXPECT_THROW(config_from_text(config_to_text(broken, "pocket"), "test", arena), ReplayError);
}

// Issue #35: a design's picture goes with the match by its hash in the config (`texture`), its
// bytes beside it; attach_textures takes only the bytes the config records.
TEST(Replay, TheConfigRecordsEachPictureByItsHash) {
  MatchConfig c = pocket_match();
  c.players[0].kite = "drawn-yakko-tuned";
  const Match m = make_match(c, test::aero());
  const PlayerConfig& p = m.config.players[0];
  EXPECT_EQ(p.texture_png, bytes_of(test::asset("kites/drawn-yakko.png")));
  EXPECT_NE(p.texture_fnv, 0u);
  EXPECT_TRUE(m.config.players[1].texture_png.empty()) << "the rectangle has no picture";
  const std::string text = config_to_text(m.config, "pocket");
  EXPECT_NE(text.find("\ntexture drawn-yakko-tuned "), std::string::npos);
  std::string arena;
  MatchConfig back = config_from_text(text, "test", arena);
  EXPECT_EQ(back.players[0].texture_fnv, p.texture_fnv);
  EXPECT_TRUE(back.players[0].texture_png.empty()) << "the bytes are not in the text";
  EXPECT_EQ(config_to_text(back, arena), text);
  EXPECT_NE(attach_textures(back, {}, true).find("has a picture"), std::string::npos);
  EXPECT_EQ(attach_textures(back, {}, false), "");
  EXPECT_NE(attach_textures(back, {{"drawn-yakko-tuned", bytes_of(test::asset("kites/drawn-star.png"))}}, false)
                .find("is not the one its config records"),
            std::string::npos);
  EXPECT_TRUE(back.players[0].texture_png.empty()) << "nothing changes on a refusal";
  EXPECT_EQ(attach_textures(back, textures_of(m.config), true), "");
  EXPECT_EQ(back.players[0].texture_png, p.texture_png);
  // A record that lies is refused, naming its line.
  const auto refused = [&](const std::string& from, const std::string& to) {
    std::string bad = text;
    bad.replace(bad.find(from), from.size(), to);
    try {
      config_from_text(bad, "test", arena);
    } catch (const ReplayError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused("texture drawn-yakko-tuned", "texture rectangle").find("a texture for 'rectangle' before"),
            std::string::npos);
  const std::size_t t = text.find("texture drawn-yakko-tuned");
  const std::string line = text.substr(t, text.find('\n', t) - t + 1);
  EXPECT_NE(refused(line, "texture drawn-yakko-tuned 0000000000000000\n").find("not 16 hex digits (and not 0)"),
            std::string::npos);
  EXPECT_NE(refused(line, line + line).find("a second texture"), std::string::npos);
  // A picture over the limits in the asset folder stops the match being made, naming the file.
  MatchConfig huge = pocket_match();
  huge.players[0].kite = "drawn-yakko-tuned";
  huge.players[0].kite_text.clear();
  const std::string dir = temp("huge-picture");
  std::filesystem::create_directories(dir + "/kites");
  std::filesystem::copy_file(test::asset("kites/drawn-yakko-tuned.kite"), dir + "/kites/drawn-yakko-tuned.kite",
                             std::filesystem::copy_options::overwrite_existing);
  std::string png = bytes_of(test::asset("kites/drawn-yakko.png"));
  png.resize(1'500'000);
  write_bytes(dir + "/kites/drawn-yakko.png", png);
  huge.players[0].kite = dir + "/kites/drawn-yakko-tuned.kite";
  try {
    make_match(huge, test::aero());
    ADD_FAILURE() << "a 1.5 MB picture was taken";
  } catch (const AssetError& e) {
    EXPECT_NE(std::string(e.what()).find("a picture of 1.50 MB"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kenka
