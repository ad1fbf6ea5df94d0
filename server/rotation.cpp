#include "server/rotation.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "kenka/asset_error.hpp"
#include "kenka/text_file.hpp"

namespace kenka::server {

namespace {

constexpr std::size_t kMaxRotationBytes = 1u << 20;  // 1 MiB: thousands of entries
constexpr std::size_t kMaxEntries = 256;

// A token as an error shows it: at most 32 bytes, only printable ASCII.
std::string shown(const std::string& t) {
  std::string out;
  for (std::size_t i = 0; i < t.size() && i < 32; ++i) out += (t[i] >= 0x20 && t[i] < 0x7f) ? t[i] : '?';
  return out + (t.size() > 32 ? "..." : "");
}

struct Parser {
  const std::string& source;
  int line = 0;

  [[noreturn]] void fail(const std::string& why) const {
    throw RotationError(source + ":" + std::to_string(line) + ": " + why);
  }
  double number(const std::string& key, const std::string& t) const {
    double v = 0.0;
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v))
      fail(key + ": '" + shown(t) + "' is not a number");
    return v;
  }
  std::uint64_t whole(const std::string& key, const std::string& t) const {
    std::uint64_t v = 0;
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || p != t.data() + t.size())
      fail(key + ": '" + shown(t) + "' is not a whole number");
    return v;
  }
  bool yes_no(const std::string& key, const std::string& t) const {
    if (t == "yes") return true;
    if (t == "no") return false;
    fail(key + ": yes or no, not '" + shown(t) + "'");
  }
  std::vector<std::string> list(const std::string& key, const std::string& t) const {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = t.find(',', start);
      const std::string item = t.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (item.empty()) fail(key + ": an empty item in '" + shown(t) + "'");
      out.push_back(item);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (out.size() > 16) fail(key + ": at most 16 items");
    return out;
  }
};

// The key that names the field offer_config refused.
std::string key_of_field(const std::string& field) {
  if (field == "fill-after") return "fill";
  if (field == "start-after") return "start";
  return field;
}

}  // namespace

std::vector<RotationEntry> parse_rotation(const std::string& text, const std::string& source) {
  std::vector<RotationEntry> entries;
  Parser p{source};
  std::istringstream in(text);
  std::string raw;
  while (std::getline(in, raw)) {
    ++p.line;
    if (auto hash = raw.find('#'); hash != std::string::npos) raw.resize(hash);
    std::istringstream words(raw);
    std::vector<std::string> t;
    for (std::string w; words >> w;) t.push_back(w);
    if (t.empty()) continue;
    if (t[0].front() == '[') {
      if (t.size() != 1 || t[0].size() < 3 || t[0].back() != ']')
        p.fail("an entry begins with its name in brackets, alone on its line: [casual-meadow]");
      const std::string name = t[0].substr(1, t[0].size() - 2);
      if (name.size() > 26) p.fail("the entry's name '" + shown(name) + "' is longer than 26 characters");
      for (char ch : name)
        if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' ||
              ch == '_'))
          p.fail("the entry's name '" + shown(name) + "': letters, digits, '-' and '_' only (it begins match ids)");
      for (const RotationEntry& e : entries)
        if (e.name == name)
          p.fail("a second entry [" + name + "] (the first is on line " + std::to_string(e.line) + ")");
      if (entries.size() >= kMaxEntries) p.fail("more than " + std::to_string(kMaxEntries) + " entries");
      RotationEntry e;
      e.name = name;
      e.line = p.line;
      e.offer.label = "casual";
      entries.push_back(e);
      continue;
    }
    if (entries.empty()) p.fail("'" + shown(t[0]) + "' before the first entry's [name]");
    RotationEntry& e = entries.back();
    MatchOffer& o = e.offer;
    const std::string& key = t[0];
    if (e.key_lines.count(key))
      p.fail(key + " a second time in [" + e.name + "] (first on line " + std::to_string(e.key_lines[key]) + ")");
    e.key_lines[key] = p.line;
    auto want = [&](std::size_t n, const char* shape) {
      if (t.size() != n + 1) p.fail(key + ": " + shape);
    };
    if (key == "label") {
      want(1, "one word: label casual");
      o.label = t[1];
    } else if (key == "arena") {
      want(1, "a name or an .arena file: arena meadow");
      o.arena = t[1];
    } else if (key == "slots") {
      want(1, "a number: slots 8");
      o.slots = static_cast<int>(std::min<std::uint64_t>(p.whole(key, t[1]), 1000));
      if (o.slots < kMinPlayers || o.slots > kMaxPlayers)
        p.fail("slots must be " + std::to_string(kMinPlayers) + " to " + std::to_string(kMaxPlayers) + ", got " + t[1]);
    } else if (key == "bots") {
      want(1, "a list: bots fighter,flier");
      o.bots = p.list(key, t[1]);
    } else if (key == "fill") {
      want(3, "the bots that take the free slots, and when: fill fighter,flier after 30");
      if (t[2] != "after") p.fail("fill: 'after', not '" + shown(t[2]) + "': fill fighter,flier after 30");
      o.fill_bots = p.list(key, t[1]);
      o.fill_after_s = p.number(key, t[3]);
    } else if (key == "start") {
      if (t.size() == 2 && t[1] == "full") {
        o.start_after_s = -1.0;
      } else if (t.size() == 3 && t[1] == "after") {
        o.start_after_s = p.number(key, t[2]);
        if (o.start_after_s == -1.0) p.fail("start: after -1 s");
      } else {
        p.fail("start: 'full' (when every slot is taken) or 'after S' (S seconds after the announcement)");
      }
    } else if (key == "seconds") {
      want(1, "the match's length: seconds 180");
      o.seconds = p.number(key, t[1]);
    } else if (key == "kites") {
      want(1, "designs by slot: kites rectangle,diamond");
      o.kites = p.list(key, t[1]);
    } else if (key == "own-kites") {
      want(1, "yes or no");
      o.own_kites = p.yes_no(key, t[1]);
    } else if (key == "line") {
      want(1, "metres: line 50");
      o.line_m = p.number(key, t[1]);
    } else if (key == "manja") {
      want(1, "coatings by slot, 0 to 1: manja 1,0.5");
      o.manja.clear();
      for (const std::string& m : p.list(key, t[1])) o.manja.push_back(p.number(key, m));
    } else if (key == "wind") {
      want(1, "m/s at 10 m: wind 6");
      o.wind_m_s = p.number(key, t[1]);
    } else if (key == "gusts") {
      want(1, "an intensity, 0 to 0.5: gusts 0.1");
      o.gusts = p.number(key, t[1]);
    } else if (key == "seed") {
      want(1, "a whole number: seed 1");
      o.seed = p.whole(key, t[1]);
    } else if (key == "teams") {
      want(1, "yes or no");
      o.teams = p.yes_no(key, t[1]);
    } else {
      p.fail("unknown key '" + shown(key) +
             "' (label, arena, slots, bots, fill, start, seconds, kites, own-kites, line, manja, wind, gusts, seed, "
             "teams)");
    }
  }
  if (entries.empty()) throw RotationError(source + ": no entries (each begins with its [name])");
  // Each entry whole, as the server would make its match.
  for (const RotationEntry& e : entries) {
    auto at = [&](const std::string& key) {
      auto it = e.key_lines.find(key);
      return source + ":" + std::to_string(it == e.key_lines.end() ? e.line : it->second) + ": ";
    };
    try {
      offer_config(e.offer);
    } catch (const OfferError& err) {
      throw RotationError(at(key_of_field(err.field())) + err.what() + " (in [" + e.name + "])");
    } catch (const AssetError& err) {
      throw RotationError(at("arena") + "arena: " + err.what() + " (in [" + e.name + "])");
    }
  }
  return entries;
}

std::vector<RotationEntry> load_rotation(const std::string& path) {
  std::string text;
  try {
    text = read_text_file(path, kMaxRotationBytes, "a rotation file");
  } catch (const AssetError& e) {
    throw RotationError(e.what());
  }
  return parse_rotation(text, path);
}

std::vector<RotationEntry> default_rotation() {
  return parse_rotation(
      "[casual]\n"
      "label casual\n"
      "arena meadow\n"
      "slots 4\n"
      "fill fighter,flier after 60\n"
      "seconds 180\n",
      "the default rotation");
}

}  // namespace kenka::server
