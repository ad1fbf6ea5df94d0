// A match's config as text, one record a line (docs/replay-format.md, "The config"): the
// replay's header, and the host's announcement that its clients rebuild the Model from.
#include <cinttypes>
#include <cstdio>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

#include "io/text_file.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/replay.hpp"
#include "platform/fnv1a.hpp"

namespace kenka {

namespace {

std::string file_text(const std::string& path) {
  return detail::read_text_file(path);
}

std::string hex(std::uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string config_to_text(const MatchConfig& c, const std::string& arena_ref) {
  std::ostringstream o;
  o << "kenka-match 1\n";
  o << "arena " << arena_ref << "\n";
  o << "arena_fnv " << hex(fnv1a(file_text(resolve_arena_path(arena_ref)))) << "\n";
  o << "seed " << c.seed << "\n";
  o << "wind " << g17(c.wind_m_s) << " " << g17(c.wind_direction_deg) << " " << g17(c.gustiness) << " "
    << g17(c.wind_spinup_s) << " " << c.wind_hz << "\n";
  o << "grid " << c.grid_cells.x() << " " << c.grid_cells.y() << " " << c.grid_cells.z() << "\n";
  o << "tick " << g17(c.dt_s) << " " << c.substeps << "\n";
  const RulesModel& r = c.rules;
  o << "rules " << (r.teams ? 1 : 0) << " " << g17(r.match_s) << " " << g17(r.points_cut) << " "
    << g17(r.points_per_cut_height_m) << " " << g17(r.points_last_flying) << " " << g17(r.kite_down_height_m) << " "
    << g17(r.launch_grace_s) << "\n";
  for (const WindChange& w : c.schedule) {
    o << "turn " << g17(w.time_s) << " " << g17(w.ramp_s) << " " << g17(w.speed_m_s) << " " << g17(w.direction_deg)
      << "\n";
  }
  for (const PlayerConfig& p : c.players) {
    o << "player " << p.name << "|" << p.kite << "|" << hex(fnv1a(file_text(resolve_kite_path(p.kite)))) << "|"
      << g17(p.line.length_m) << "|" << p.line.segments << "|" << p.line.material << "|" << g17(p.line.diameter_m)
      << "|" << g17(p.line.abrasiveness) << "|" << p.team << "|" << p.bot << "\n";
  }
  return o.str();
}

MatchConfig config_from_text(const std::string& text, const std::string& source, std::string& arena_ref) {
  MatchConfig c;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  auto fail = [&](const std::string& what) {
    throw ReplayError(source + ": config line " + std::to_string(n) + ": " + what);
  };
  bool have_arena = false;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream l(line);
    std::string key;
    l >> key;
    if (key == "kenka-match") {
      int v = 0;
      l >> v;
      if (v != 1) fail("config version " + std::to_string(v) + " is not 1");
    } else if (key == "arena") {
      l >> arena_ref;
      try {
        c.arena = load_arena(resolve_arena_path(arena_ref));
      } catch (const AssetError& e) {
        fail(std::string("the replay's arena: ") + e.what());
      }
      have_arena = true;
    } else if (key == "arena_fnv") {
      std::string h;
      l >> h;
      if (h != hex(fnv1a(file_text(resolve_arena_path(arena_ref))))) {
        fail("the arena file " + resolve_arena_path(arena_ref) + " has changed since the replay was recorded");
      }
    } else if (key == "seed") {
      l >> c.seed;
    } else if (key == "wind") {
      l >> c.wind_m_s >> c.wind_direction_deg >> c.gustiness >> c.wind_spinup_s >> c.wind_hz;
    } else if (key == "grid") {
      l >> c.grid_cells.x() >> c.grid_cells.y() >> c.grid_cells.z();
    } else if (key == "tick") {
      l >> c.dt_s >> c.substeps;
    } else if (key == "rules") {
      int teams = 0;
      RulesModel& r = c.rules;
      l >> teams >> r.match_s >> r.points_cut >> r.points_per_cut_height_m >> r.points_last_flying >>
          r.kite_down_height_m >> r.launch_grace_s;
      r.teams = teams != 0;
    } else if (key == "turn") {
      WindChange w;
      l >> w.time_s >> w.ramp_s >> w.speed_m_s >> w.direction_deg;
      c.schedule.push_back(w);
    } else if (key == "player") {
      std::string rest;
      std::getline(l, rest);
      if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
      std::vector<std::string> f;
      std::stringstream parts(rest);
      std::string item;
      while (std::getline(parts, item, '|')) f.push_back(item);
      if (!rest.empty() && rest.back() == '|') f.emplace_back();  // a person: no bot named last
      if (f.size() != 10) fail("a player needs 10 fields, got " + std::to_string(f.size()));
      PlayerConfig p;
      p.name = f[0];
      p.kite = f[1];
      std::string kite_text;
      try {
        kite_text = file_text(resolve_kite_path(p.kite));
      } catch (const AssetError& e) {
        fail(std::string("the replay's kite: ") + e.what());
      }
      if (f[2] != hex(fnv1a(kite_text)))
        fail("the kite file " + resolve_kite_path(p.kite) + " has changed since the replay was recorded");
      try {
        p.line.length_m = std::stod(f[3]);
        p.line.segments = std::stoi(f[4]);
        p.line.material = f[5];
        p.line.diameter_m = std::stod(f[6]);
        p.line.abrasiveness = std::stod(f[7]);
        p.team = std::stoi(f[8]);
      } catch (const std::exception&) {
        fail("a player's numbers do not parse");
      }
      p.bot = f[9];
      c.players.push_back(p);
    } else if (!key.empty()) {
      fail("unknown key '" + key + "'");
    }
    if (l.fail() && key != "player") fail("the values of '" + key + "' do not parse");
  }
  if (!have_arena) fail("no arena");
  return c;
}

}  // namespace kenka
