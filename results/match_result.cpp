#include "results/match_result.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace kenka::results {

std::string PlayerResult::identity() const {
  if (!bot.empty()) return "bot:" + bot;
  if (!key.empty()) return "key:" + key;
  return "name:" + name;
}

std::vector<int> places_of(const std::vector<double>& points) {
  std::vector<int> places(points.size(), 1);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < points.size(); ++j)
      if (points[j] > points[i]) ++places[i];
  return places;
}

nlohmann::json to_json(const MatchResult& r) {
  nlohmann::json players = nlohmann::json::array(), cuts = nlohmann::json::array();
  for (const PlayerResult& p : r.players)
    players.push_back({{"name", p.name}, {"key", p.key}, {"bot", p.bot}, {"place", p.place}, {"points", p.points}});
  for (const CutResult& c : r.cuts)
    cuts.push_back({{"cutter", c.cutter}, {"cut", c.cut}, {"at_s", c.at_s}, {"height_m", c.height_m}});
  return {{"match_id", r.match_id},
          {"arena", r.arena},
          {"label", r.label},
          {"started_unix_s", r.started_unix_s},
          {"ended_unix_s", r.ended_unix_s},
          {"seconds", r.seconds},
          {"players", players},
          {"cuts", cuts},
          {"replay", r.replay},
          {"state_hash", r.state_hash},
          {"host_version", r.host_version}};
}

MatchResult result_from_json(const nlohmann::json& j) {
  // Each field read as the kind it must be, and integers in range, before any conversion:
  // nlohmann's get<> turns a float into an integer with a cast whose overflow is undefined
  // (found by the `result` fuzz harness: a start time of 1.8e42).
  const auto field = [](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key)) throw std::invalid_argument(std::string("a result without '") + key + "'");
    return o.at(key);
  };
  const auto text = [&](const nlohmann::json& o, const char* key) {
    const nlohmann::json& v = field(o, key);
    if (!v.is_string()) throw std::invalid_argument(std::string("a result whose '") + key + "' is not text");
    return v.get<std::string>();
  };
  const auto integer = [&](const nlohmann::json& o, const char* key, std::int64_t lo, std::int64_t hi) {
    const nlohmann::json& v = field(o, key);
    if (!v.is_number_integer())
      throw std::invalid_argument(std::string("a result whose '") + key + "' is not an integer");
    if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)
                               : (v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi))
      throw std::invalid_argument(std::string("a result whose '") + key + "' is out of range");
    return v.get<std::int64_t>();
  };
  const auto number = [&](const nlohmann::json& o, const char* key) {
    const nlohmann::json& v = field(o, key);
    if (!v.is_number()) throw std::invalid_argument(std::string("a result whose '") + key + "' is not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw std::invalid_argument(std::string("a result whose '") + key + "' is not finite");
    return d;
  };
  const auto array = [&](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
    const nlohmann::json& v = field(o, key);
    if (!v.is_array()) throw std::invalid_argument(std::string("a result whose '") + key + "' is not a list");
    return v;
  };
  constexpr std::int64_t kSeats = 1 << 16, kTime = std::int64_t{1} << 40;  // far past any real match
  MatchResult r;
  r.match_id = text(j, "match_id");
  if (r.match_id.empty()) throw std::invalid_argument("a result without a match id");
  r.arena = text(j, "arena");
  r.label = text(j, "label");
  r.started_unix_s = integer(j, "started_unix_s", -kTime, kTime);
  r.ended_unix_s = integer(j, "ended_unix_s", -kTime, kTime);
  r.seconds = number(j, "seconds");
  for (const auto& p : array(j, "players")) {
    PlayerResult pr;
    pr.name = text(p, "name");
    pr.key = text(p, "key");
    pr.bot = text(p, "bot");
    pr.place = static_cast<int>(integer(p, "place", 0, kSeats));
    pr.points = number(p, "points");
    r.players.push_back(pr);
  }
  for (const auto& c : array(j, "cuts"))
    r.cuts.push_back(CutResult{static_cast<int>(integer(c, "cutter", -1, kSeats)),
                               static_cast<int>(integer(c, "cut", -1, kSeats)), number(c, "at_s"),
                               number(c, "height_m")});
  r.replay = text(j, "replay");
  r.state_hash = text(j, "state_hash");
  r.host_version = text(j, "host_version");
  return r;
}

}  // namespace kenka::results
