#include "server/match_offer.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include "kenka/asset_error.hpp"
#include "kenka/bots.hpp"
#include "kenka/design_rules.hpp"

namespace kenka::server {

namespace {

void in_range(const char* field, double v, double lo, double hi, const char* unit) {
  if (!(v >= lo && v <= hi)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "must be %g to %g%s%s, got %g", lo, hi, *unit ? " " : "", unit, v);
    throw OfferError(field, buf);
  }
}

void bot_kinds(const char* field, const std::vector<std::string>& bots) {
  for (const std::string& b : bots) {
    BotKind k;
    if (!parse_bot_kind(b, k)) throw OfferError(field, "unknown bot '" + b + "' (flier, fighter, chaos)");
  }
}

}  // namespace

MatchConfig offer_config(const MatchOffer& o) {
  if (o.label.size() > 32) throw OfferError("label", "at most 32 characters");
  for (char ch : o.label)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' || ch == '_'))
      throw OfferError("label", "letters, digits, '-' and '_' only, not '" + o.label + "'");
  bot_kinds("bots", o.bots);
  bot_kinds("fill", o.fill_bots);
  const int slots = o.slots != 0 ? o.slots : std::max(2, static_cast<int>(o.bots.size()) + 1);
  if (slots < kMinPlayers || slots > kMaxPlayers)
    throw OfferError("slots", "must be " + std::to_string(kMinPlayers) + " to " + std::to_string(kMaxPlayers) +
                                  ", got " + std::to_string(slots));
  if (static_cast<int>(o.bots.size()) > slots)
    throw OfferError("bots",
                     "names " + std::to_string(o.bots.size()) + " bots for " + std::to_string(slots) + " slots");
  in_range("fill-after", o.fill_after_s, 0.0, 3600.0, "s");
  in_range("seconds", o.seconds, 1e-3, 3600.0, "s");
  if (o.start_after_s != -1.0) in_range("start-after", o.start_after_s, 0.0, 3600.0, "s");
  in_range("line", o.line_m, 5.0, 500.0, "m");
  in_range("wind", o.wind_m_s, 0.0, 30.0, "m/s");
  in_range("gusts", o.gusts, 0.0, 0.5, "");
  if (o.kites.empty()) throw OfferError("kites", "names no kite");
  if (o.manja.empty()) throw OfferError("manja", "names no coating");
  for (double m : o.manja) in_range("manja", m, 0.0, 1.0, "");

  MatchConfig c;
  c.arena = load_arena(resolve_arena_path(o.arena));
  c.rules.match_s = o.seconds;
  c.rules.teams = o.teams;
  for (int i = 0; i < slots; ++i) {
    PlayerConfig p;
    if (i < static_cast<int>(o.bots.size())) {
      p.bot = o.bots[i];
      p.name = o.bots[i] + " " + std::to_string(i + 1);
    } else {
      p.name = "slot " + std::to_string(i + 1);
    }
    p.kite = o.kites[i % o.kites.size()];
    // Every kite the host announces is one the match allows (issue #35): its players fly
    // against it.
    try {
      if (const std::string why = design_problem(load_kite_design(resolve_kite_path(p.kite))); !why.empty())
        throw OfferError("kites", p.kite + ": " + why);
    } catch (const AssetError& e) {
      throw OfferError("kites", e.what());
    }
    p.line.length_m = o.line_m;
    p.line.segments = static_cast<int>(o.line_m + 0.5);
    p.line.abrasiveness = o.manja[i % o.manja.size()];
    p.team = c.rules.teams ? i % 2 : i;
    c.players.push_back(p);
  }
  c.wind_m_s = o.wind_m_s;
  c.gustiness = o.gusts;
  c.seed = o.seed;
  return c;
}

std::string fresh_match_id(const std::string& stem) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "%04x", static_cast<unsigned>(std::random_device{}() & 0xffffu));
  return stem.substr(0, 27) + "-" + hex;
}

std::string match_id_problem(const std::string& id) {
  if (id.empty() || id.size() > 32) return "1 to 32 characters";
  for (char ch : id) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '.' ||
                    ch == '_' || ch == '-';
    if (!ok || id[0] == '.') return "letters, digits, '.', '_' and '-' only (not starting with '.'), not '" + id + "'";
  }
  return std::string();
}

}  // namespace kenka::server
