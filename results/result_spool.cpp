#include "results/result_spool.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace kenka::results {

namespace fs = std::filesystem;

namespace {

// A file name for a match id: its safe characters kept, each other byte as %XX.
std::string file_name(const std::string& id) {
  std::string out;
  for (unsigned char c : id) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.') {
      out += static_cast<char>(c);
    } else {
      char b[4];
      std::snprintf(b, sizeof b, "%%%02X", c);
      out += b;
    }
  }
  return out + ".json";
}

void write_whole(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) throw StoreError("the results spool: cannot write " + tmp + " (" + std::strerror(errno) + ")");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      throw StoreError("the results spool: writing " + tmp + " failed (" + std::strerror(errno) + ")");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0 || std::rename(tmp.c_str(), path.c_str()) != 0)
    throw StoreError("the results spool: cannot keep " + path + " (" + std::strerror(errno) + ")");
}

}  // namespace

ResultSpool::ResultSpool(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_, ec)) throw StoreError("the results spool " + dir_ + ": not a folder that can be made");
}

std::string ResultSpool::default_dir() {
  if (const char* x = std::getenv("XDG_STATE_HOME"); x && *x == '/') return std::string(x) + "/kenka/results-spool";
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : ".") + "/.local/state/kenka/results-spool";
}

void ResultSpool::add(const MatchResult& r) {
  write_whole((fs::path(dir_) / file_name(r.match_id)).string(), to_json(r).dump() + "\n");
}

std::vector<std::string> ResultSpool::files() const {
  std::vector<std::pair<fs::file_time_type, std::string>> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    if (e.path().extension() == ".json" && e.is_regular_file(ec)) found.emplace_back(e.last_write_time(ec), e.path());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

std::size_t ResultSpool::waiting() const {
  return files().size();
}

Delivery ResultSpool::deliver(ResultStore& store) {
  Delivery d;
  const std::vector<std::string> all = files();
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::string& f = all[i];
    MatchResult r;
    try {
      std::ifstream in(f, std::ios::binary);
      std::stringstream text;
      text << in.rdbuf();
      r = result_from_json(nlohmann::json::parse(text.str()));
    } catch (const std::exception& e) {
      std::error_code ec;
      fs::rename(f, f + ".bad", ec);
      d.why = f + " is not a result (" + e.what() + "): moved aside to " + f + ".bad";
      continue;
    }
    try {
      (store.write(r) ? d.written : d.known) += 1;
    } catch (const StoreError& e) {
      d.waiting = static_cast<int>(all.size() - i);
      d.why = e.what();
      return d;
    }
    std::error_code ec;
    fs::remove(f, ec);
  }
  return d;
}

}  // namespace kenka::results
