#include "results/match_result.hpp"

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
  const auto need = [&](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key)) throw std::invalid_argument(std::string("a result without '") + key + "'");
    return o.at(key);
  };
  try {
    MatchResult r;
    r.match_id = need(j, "match_id").get<std::string>();
    if (r.match_id.empty()) throw std::invalid_argument("a result without a match id");
    r.arena = need(j, "arena").get<std::string>();
    r.label = need(j, "label").get<std::string>();
    r.started_unix_s = need(j, "started_unix_s").get<std::int64_t>();
    r.ended_unix_s = need(j, "ended_unix_s").get<std::int64_t>();
    r.seconds = need(j, "seconds").get<double>();
    for (const auto& p : need(j, "players")) {
      PlayerResult pr;
      pr.name = need(p, "name").get<std::string>();
      pr.key = need(p, "key").get<std::string>();
      pr.bot = need(p, "bot").get<std::string>();
      pr.place = need(p, "place").get<int>();
      pr.points = need(p, "points").get<double>();
      r.players.push_back(pr);
    }
    for (const auto& c : need(j, "cuts"))
      r.cuts.push_back(CutResult{need(c, "cutter").get<int>(), need(c, "cut").get<int>(), need(c, "at_s").get<double>(),
                                 need(c, "height_m").get<double>()});
    r.replay = need(j, "replay").get<std::string>();
    r.state_hash = need(j, "state_hash").get<std::string>();
    r.host_version = need(j, "host_version").get<std::string>();
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("a result whose fields are of the wrong kind (") + e.what() + ")");
  }
}

}  // namespace kenka::results
