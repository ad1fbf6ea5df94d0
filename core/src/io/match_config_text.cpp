// A match's config as text, one record a line (docs/replay-format.md, "The config"): the
// replay's header, and the host's announcement that its clients rebuild the Model from.
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/regular_file.hpp"
#include "io/text_file.hpp"
#include "kenka/arena.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/design_rules.hpp"
#include "kenka/kite_design.hpp"
#include "kenka/line_material.hpp"
#include "kenka/replay.hpp"
#include "platform/fnv1a.hpp"

namespace kenka {

namespace {

// An asset's text by its name, as the config names it; refused for a path.
std::string asset_text(const std::string& what, const std::string& ref, const char* folder, const char* extension,
                       std::size_t max_bytes, const char* kind) {
  if (!is_asset_name(ref)) {
    throw ReplayError("the " + what + " '" + detail::shown(ref) +
                      "' is given by path: a replay or a hosted match names " +
                      "its kites and arena from the asset folder (put the file in " + asset_dir() + "/" + folder +
                      "/, or in a folder of your own given by --assets, and name it)");
  }
  return detail::read_text_file(asset_path(folder, ref, extension), max_bytes, kind);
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

// A design's text on one line of the config: backslash, newline, return and tab as \\ \n \r
// \t, any other byte under 0x20 and 0x7f as \xNN; everything else as it is.
std::string escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size() + text.size() / 16);
  for (unsigned char ch : text) {
    switch (ch) {
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (ch < 0x20 || ch == 0x7f) {
          char b[8];
          std::snprintf(b, sizeof b, "\\x%02x", ch);
          out += b;
        } else {
          out += static_cast<char>(ch);
        }
    }
  }
  return out;
}

// The design's text back; false for an escape that escaped() does not write.
bool unescaped(const std::string& line, std::string& text) {
  text.clear();
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) return false;
    if (ch != '\\') {
      text += ch;
      continue;
    }
    if (++i == line.size()) return false;
    switch (line[i]) {
      case '\\':
        text += '\\';
        break;
      case 'n':
        text += '\n';
        break;
      case 'r':
        text += '\r';
        break;
      case 't':
        text += '\t';
        break;
      case 'x': {
        if (i + 2 >= line.size()) return false;
        unsigned value = 0;
        auto [p, ec] = std::from_chars(line.data() + i + 1, line.data() + i + 3, value, 16);
        if (ec != std::errc() || p != line.data() + i + 3) return false;
        text += static_cast<char>(value);
        i += 2;
        break;
      }
      default:
        return false;
    }
  }
  return true;
}

// Each player's design text: the one the config carries, else the asset file's.
std::string design_text_of(const PlayerConfig& p) {
  return p.kite_text.empty() ? asset_text("kite", p.kite, "kites", ".kite", detail::kMaxKiteFileBytes, "a kite file")
                             : p.kite_text;
}

}  // namespace

std::string config_to_text(const MatchConfig& c, const std::string& arena_ref) {
  std::ostringstream o;
  o << "kenka-match 1\n";
  o << "arena " << arena_ref << "\n";
  o << "arena_fnv "
    << hex(fnv1a(asset_text("arena", arena_ref, "arenas", ".arena", detail::kMaxArenaFileBytes, "an arena file")))
    << "\n";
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
  // Each design the players fly, once, before the players (issue #35): a replay verifies, and a
  // client builds the match, from these, whatever their own asset folders hold.
  std::set<std::string> written;
  for (const PlayerConfig& p : c.players) {
    if (!is_asset_name(p.kite)) design_text_of(p);  // refuses a path, naming it
    if (!written.insert(p.kite).second) continue;
    const std::string text = design_text_of(p);
    o << "design " << p.kite << " " << hex(fnv1a(text)) << " " << escaped(text) << "\n";
    // Its picture by hash and size: the bytes go beside the config (replay-format.md).
    if (p.texture_fnv != 0) o << "texture " << p.kite << " " << hex(p.texture_fnv) << "\n";
  }
  for (const PlayerConfig& p : c.players) {
    o << "player " << p.name << "|" << p.kite << "|" << hex(fnv1a(design_text_of(p))) << "|" << g17(p.line.length_m)
      << "|" << p.line.segments << "|" << p.line.material << "|" << g17(p.line.diameter_m) << "|"
      << g17(p.line.abrasiveness) << "|" << p.team << "|" << p.bot << "\n";
  }
  return o.str();
}

namespace {

// The config's reader, one record at a time: every value parsed whole, finite and in range, so
// that a config from a replay or from a host's announcement (which anyone may write) is refused
// with the line and the value, never taken as a NaN, a 4096^3 grid or a file elsewhere.
struct ConfigLine {
  const std::string& source;
  int n;
  std::vector<std::string> t;  // t[0] the key

  [[noreturn]] void fail(const std::string& what) const {
    throw ReplayError(source + ": config line " + std::to_string(n) + ": " + what);
  }
  void need(std::size_t values) const {
    if (t.size() != values + 1)
      fail("'" + detail::shown(t[0]) + "' takes " + std::to_string(values) + " values, got " +
           std::to_string(t.size() - 1));
  }
  double num(std::size_t i, const char* what, double lo, double hi) const { return number(t[i], what, lo, hi); }
  double number(const std::string& token, const char* what, double lo, double hi) const {
    double v = 0.0;
    auto [p, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || p != token.data() + token.size() || !std::isfinite(v))
      fail(std::string(what) + " '" + detail::shown(token) + "' is not a finite number");
    if (!(v >= lo && v <= hi))
      fail(std::string(what) + " " + g17(v) + " is out of range (" + g17(lo) + " to " + g17(hi) + ")");
    return v;
  }
  long long integer(const std::string& token, const char* what, long long lo, long long hi) const {
    long long v = 0;
    auto [p, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || p != token.data() + token.size())
      fail(std::string(what) + " '" + detail::shown(token) + "' is not an integer");
    if (v < lo || v > hi)
      fail(std::string(what) + " " + std::to_string(v) + " is out of range (" + std::to_string(lo) + " to " +
           std::to_string(hi) + ")");
    return v;
  }
  // An asset named from the asset folder: a config never names a path (issue #34: a replay's
  // `arena ../../../../etc/passwd` was opened and its first line printed).
  std::string asset_name(const std::string& token, const char* what) const {
    if (!is_asset_name(token))
      fail(std::string(what) + " '" + detail::shown(token) +
           "' is not an asset's name (letters, digits, '.', '_', '-'; a replay or a hosted match names its assets "
           "from the asset folder, never by path)");
    return token;
  }
};

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool is_hex16(const std::string& s) {
  return s.size() == 16 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

constexpr std::size_t kMaxTurns = 1024;
constexpr std::size_t kMaxNameBytes = 64;

}  // namespace

MatchConfig config_from_text(const std::string& text, const std::string& source, std::string& arena_ref) {
  MatchConfig c;
  std::istringstream in(text);
  std::string raw;
  int n = 0;
  bool have_version = false, have_arena = false;
  std::string arena_text;
  std::set<std::string> seen;
  std::map<std::string, std::string> designs;     // name -> text, from the `design` records
  std::map<std::string, std::uint64_t> textures;  // name -> its picture's hash (the bytes come apart)
  while (std::getline(in, raw)) {
    ++n;
    ConfigLine l{source, n, words(raw)};
    if (l.t.empty()) continue;
    const std::string& key = l.t[0];
    if (!have_version && key != "kenka-match") l.fail("the config does not start with 'kenka-match 1'");
    if (key != "turn" && key != "player" && key != "design" && key != "texture" && !seen.insert(key).second)
      l.fail("a second '" + detail::shown(key) + "'");
    if (key == "kenka-match") {
      l.need(1);
      if (l.t[1] != "1") l.fail("config version '" + detail::shown(l.t[1]) + "' is not 1");
      have_version = true;
    } else if (key == "arena") {
      l.need(1);
      arena_ref = l.asset_name(l.t[1], "the arena");
      const std::string path = asset_path("arenas", arena_ref, ".arena");
      try {
        arena_text = detail::read_text_file(path, detail::kMaxArenaFileBytes, "an arena file");
        c.arena = parse_arena(arena_text, path);
      } catch (const AssetError& e) {
        l.fail(std::string("the arena: ") + e.what());
      }
      have_arena = true;
    } else if (key == "arena_fnv") {
      l.need(1);
      if (!have_arena) l.fail("'arena_fnv' before 'arena'");
      if (!is_hex16(l.t[1])) l.fail("the arena's hash is not 16 hex digits");
      if (l.t[1] != hex(fnv1a(arena_text)))
        l.fail("the arena file " + asset_path("arenas", arena_ref, ".arena") +
               " has changed since the match was recorded");
    } else if (key == "seed") {
      l.need(1);
      auto [p, ec] = std::from_chars(l.t[1].data(), l.t[1].data() + l.t[1].size(), c.seed);
      if (ec != std::errc() || p != l.t[1].data() + l.t[1].size()) l.fail("the seed is not a 64-bit number");
    } else if (key == "wind") {
      l.need(5);
      c.wind_m_s = l.num(1, "the wind speed (m/s)", 0.0, 60.0);
      c.wind_direction_deg = l.num(2, "the wind direction (deg)", -360.0, 360.0);
      c.gustiness = l.num(3, "the gustiness", 0.0, 0.5);
      c.wind_spinup_s = l.num(4, "the wind's spin-up (s)", 0.0, 600.0);
      c.wind_hz = static_cast<int>(l.integer(l.t[5], "the wind's rate (Hz)", 1, 120));
    } else if (key == "grid") {
      l.need(3);
      for (int i = 0; i < 3; ++i) c.grid_cells[i] = static_cast<int>(l.integer(l.t[1 + i], "a grid's cells", 0, 1024));
    } else if (key == "tick") {
      l.need(2);
      c.dt_s = l.num(1, "the tick (s)", 1e-4, 0.05);
      c.substeps = static_cast<int>(l.integer(l.t[2], "the substeps", 1, 64));
    } else if (key == "rules") {
      l.need(7);
      RulesModel& r = c.rules;
      r.teams = l.integer(l.t[1], "the teams flag", 0, 1) != 0;
      r.match_s = l.num(2, "the match's length (s)", 1e-3, 3600.0);
      r.points_cut = l.num(3, "the points for a cut", -1e6, 1e6);
      r.points_per_cut_height_m = l.num(4, "the points per metre of a cut's height", -1e6, 1e6);
      r.points_last_flying = l.num(5, "the points for the last kite flying", -1e6, 1e6);
      r.kite_down_height_m = l.num(6, "the height a kite is down at (m)", 0.0, 1000.0);
      r.launch_grace_s = l.num(7, "the launch's grace (s)", 0.0, 3600.0);
    } else if (key == "turn") {
      l.need(4);
      if (c.schedule.size() == kMaxTurns) l.fail("more than " + std::to_string(kMaxTurns) + " wind turns");
      WindChange w;
      w.time_s = l.num(1, "a turn's time (s)", 0.0, 1e5);
      w.ramp_s = l.num(2, "a turn's ramp (s)", 0.0, 3600.0);
      w.speed_m_s = l.num(3, "a turn's wind speed (m/s)", 0.0, 60.0);
      w.direction_deg = l.num(4, "a turn's direction (deg)", -360.0, 360.0);
      if (!c.schedule.empty() && w.time_s < c.schedule.back().time_s) l.fail("the wind's turns are not in time order");
      c.schedule.push_back(w);
    } else if (key == "design") {
      // design NAME FNV TEXT: the design itself, its text escaped onto the line (issue #35).
      if (l.t.size() < 4) l.fail("'design' takes a name, a hash and the design's text");
      const std::string name = l.asset_name(l.t[1], "the design");
      if (designs.size() == static_cast<std::size_t>(kMaxPlayers)) l.fail("more designs than players can fly");
      if (designs.count(name)) l.fail("a second design '" + name + "'");
      if (!is_hex16(l.t[2])) l.fail("the design's hash is not 16 hex digits");
      // The text: what follows "design NAME HASH ", as config_to_text writes it.
      const std::string lead = "design " + l.t[1] + " " + l.t[2] + " ";
      if (raw.compare(0, lead.size(), lead) != 0)
        l.fail("'design' is written 'design NAME HASH TEXT', one space apart");
      const std::size_t at = lead.size();
      if (raw.size() - at > 2 * detail::kMaxKiteFileBytes) l.fail("the design '" + name + "' is over 1 MiB");
      std::string text;
      if (!unescaped(raw.substr(at), text))
        l.fail("the design '" + name + "' holds an escape it cannot be written with");
      if (text.size() > detail::kMaxKiteFileBytes) l.fail("the design '" + name + "' is over 1 MiB");
      if (l.t[2] != hex(fnv1a(text))) l.fail("the design '" + name + "' does not match its hash");
      try {
        (void)parse_kite_design(text, name + ".kite");
      } catch (const AssetError& e) {
        l.fail(std::string("the design: ") + e.what());
      }
      designs[name] = text;
    } else if (key == "texture") {
      // texture NAME FNV: the named design's picture, whose bytes travel beside the config.
      l.need(2);
      const std::string name = l.asset_name(l.t[1], "the texture's design");
      if (!designs.count(name)) l.fail("a texture for '" + name + "' before its design");
      if (textures.count(name)) l.fail("a second texture for '" + name + "'");
      if (!is_hex16(l.t[2]) || l.t[2] == hex(0)) l.fail("the texture's hash is not 16 hex digits (and not 0)");
      textures[name] = std::stoull(l.t[2], nullptr, 16);
    } else if (key == "player") {
      if (c.players.size() == static_cast<std::size_t>(kMaxPlayers))
        l.fail("more than " + std::to_string(kMaxPlayers) + " players");
      std::string rest = raw.substr(raw.find("player") + 6);
      if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
      std::vector<std::string> f;
      std::stringstream parts(rest);
      std::string item;
      while (std::getline(parts, item, '|')) f.push_back(item);
      if (!rest.empty() && rest.back() == '|') f.emplace_back();  // a person: no bot named last
      if (f.size() != 10) l.fail("a player needs 10 fields, got " + std::to_string(f.size()));
      PlayerConfig p;
      if (f[0].size() > kMaxNameBytes)
        l.fail("a player's name is longer than " + std::to_string(kMaxNameBytes) + " bytes");
      for (unsigned char ch : f[0])
        if (ch < 0x20 || ch == 0x7f) l.fail("a player's name holds a control character");
      p.name = f[0];
      p.kite = l.asset_name(f[1], "the kite");
      if (!is_hex16(f[2])) l.fail("the kite's hash is not 16 hex digits");
      if (const auto d = designs.find(p.kite); d != designs.end()) {
        // The design the config carries: the asset folder is not read.
        if (f[2] != hex(fnv1a(d->second))) l.fail("the player's kite is not the design the config carries");
        p.kite_text = d->second;
        if (const auto t = textures.find(p.kite); t != textures.end()) p.texture_fnv = t->second;
      } else {
        // A config without its designs (replays before issue #35): the asset folder's file,
        // which must be the one the match was recorded with.
        const std::string kite_path = asset_path("kites", p.kite, ".kite");
        try {
          p.kite_text = detail::read_text_file(kite_path, detail::kMaxKiteFileBytes, "a kite file");
        } catch (const AssetError& e) {
          l.fail(std::string("the kite: ") + e.what());
        }
        if (f[2] != hex(fnv1a(p.kite_text)))
          l.fail("the kite file " + kite_path + " has changed since the match was recorded");
      }
      p.line.length_m = l.number(f[3], "the line's length (m)", 5.0, 500.0);
      p.line.segments = static_cast<int>(l.integer(f[4], "the line's segments", 1, 5000));
      if (find_line_material(f[5]) == nullptr) l.fail("unknown line material '" + detail::shown(f[5]) + "'");
      p.line.material = f[5];
      p.line.diameter_m = l.number(f[6], "the line's diameter (m)", 1e-5, 0.02);
      p.line.abrasiveness = l.number(f[7], "the line's coating", 0.0, 1.0);
      p.team = static_cast<int>(l.integer(f[8], "a team", 0, kMaxPlayers - 1));
      if (f[9].size() > 16) l.fail("a bot's kind is longer than 16 bytes");
      p.bot = f[9];
      c.players.push_back(p);
    } else {
      l.fail("unknown key '" + detail::shown(key) + "'");
    }
  }
  if (!have_version) throw ReplayError(source + ": the config is empty (no 'kenka-match 1')");
  if (!have_arena) throw ReplayError(source + ": the config names no arena");
  return c;
}

void set_texture(PlayerConfig& p, std::string png) {
  p.texture_fnv = png.empty() ? 0 : fnv1a(png);
  p.texture_png = std::move(png);
}

std::map<std::string, std::string> textures_of(const MatchConfig& c) {
  std::map<std::string, std::string> out;
  for (const PlayerConfig& p : c.players)
    if (p.texture_fnv != 0 && !p.texture_png.empty()) out.emplace(p.kite, p.texture_png);
  return out;
}

std::string attach_textures(MatchConfig& c, const std::map<std::string, std::string>& by_kite, bool require_all) {
  std::vector<std::pair<std::size_t, const std::string*>> given;
  for (std::size_t i = 0; i < c.players.size(); ++i) {
    const PlayerConfig& p = c.players[i];
    if (p.texture_fnv == 0) continue;
    const auto it = by_kite.find(p.kite);
    if (it == by_kite.end()) {
      if (require_all) return "the kite '" + p.kite + "' has a picture (texture " + hex(p.texture_fnv) + ") not given";
      continue;
    }
    if (fnv1a(it->second) != p.texture_fnv)
      return "the picture given for the kite '" + p.kite + "' is not the one its config records (texture " +
             hex(p.texture_fnv) + ")";
    if (const std::string why = texture_problem(it->second); !why.empty())
      return "the picture of the kite '" + p.kite + "': " + why;
    given.emplace_back(i, &it->second);
  }
  for (const auto& [i, png] : given) c.players[i].texture_png = *png;
  return "";
}

}  // namespace kenka
