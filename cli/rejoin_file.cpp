#include "cli/rejoin_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "cli/atomic_file.hpp"

namespace kenka::cli {

namespace {

// Makes the folder and any missing above it (mkdir -p), each 0700.
void make_dir(const std::string& path) {
  for (std::size_t at = 1; at <= path.size(); ++at) {
    if (at < path.size() && path[at] != '/') continue;
    const std::string part = path.substr(0, at);
    if (::mkdir(part.c_str(), 0700) != 0 && errno != EEXIST)
      throw std::runtime_error(part + ": cannot make the folder (" + std::strerror(errno) + ")");
  }
}

}  // namespace

std::string state_dir() {
  std::string base;
  if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x == '/') {
    base = x;
  } else if (const char* h = std::getenv("HOME"); h && *h == '/') {
    base = std::string(h) + "/.local";
    make_dir(base);
    base += "/state";
  } else {
    throw std::runtime_error("no folder to keep what a rejoin needs: set XDG_STATE_HOME or HOME");
  }
  make_dir(base);
  const std::string dir = base + "/kenka";
  make_dir(dir);
  return dir;
}

std::string rejoin_path(const std::string& match) {
  for (char c : match) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!ok || match.empty() || match[0] == '.')
      throw std::runtime_error("'" + match + "' is not a match id (letters, digits, '.', '_' and '-')");
  }
  if (match.empty()) throw std::runtime_error("an empty match id");
  return state_dir() + "/rejoin-" + match + ".json";
}

void save_rejoin(const RejoinRecord& r) {
  nlohmann::ordered_json j;
  j["match"] = r.match;
  j["player"] = r.player;
  j["name"] = r.name;
  j["host_key"] = r.host_key;
  j["incarnation"] = std::to_string(r.incarnation);
  j["identity_secret"] = net::to_hex(r.identity.secret.data(), r.identity.secret.size());
  write_file_atomically(rejoin_path(r.match), j.dump(2) + "\n", 0600);
}

RejoinRecord load_rejoin(const std::string& match) {
  const std::string path = rejoin_path(match);
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT)
      throw std::runtime_error("nothing to rejoin match " + match + " with: " + path +
                               " is missing (it is written when you join from this account)");
    throw std::runtime_error(path + ": " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) throw std::runtime_error(path + ": not a plain file");
  if (st.st_mode & 077) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::runtime_error(path + " holds your player's key and others can read it (mode " + mode +
                             "): chmod 600 it, or remove it");
  }
  if (st.st_size > 4096) throw std::runtime_error(path + ": too large to be a rejoin file");
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  RejoinRecord r;
  try {
    const nlohmann::json j = nlohmann::json::parse(text.str());
    r.match = j.at("match").get<std::string>();
    r.player = j.at("player").get<int>();
    r.name = j.at("name").get<std::string>();
    r.host_key = j.at("host_key").get<std::string>();
    r.incarnation = std::stoull(j.at("incarnation").get<std::string>());
    const std::string secret = j.at("identity_secret").get<std::string>();
    std::uint8_t sk[64];
    if (!net::from_hex(secret, sk, sizeof sk)) throw std::runtime_error("identity_secret is not 128 hex digits");
    const bool ok = net::SigningKey::from_secret(sk, r.identity);
    std::memset(sk, 0, sizeof sk);
    if (!ok) throw std::runtime_error("identity_secret is not an Ed25519 key");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a rejoin file (" + e.what() + ")");
  }
  if (r.match != match) throw std::runtime_error(path + ": it is for match '" + r.match + "'");
  if (r.player < 0 || r.player > 255) throw std::runtime_error(path + ": player " + std::to_string(r.player));
  if (!net::is_fingerprint(r.host_key)) throw std::runtime_error(path + ": host_key is not a key's fingerprint");
  return r;
}

}  // namespace kenka::cli
