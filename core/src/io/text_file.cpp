#include "io/text_file.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/regular_file.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/text_file.hpp"

namespace kenka {

std::string read_text_file(const std::string& path, std::size_t max_bytes, const char* kind) {
  return detail::read_text_file(path, max_bytes, kind);
}

}  // namespace kenka

namespace kenka::detail {

std::string read_text_file(const std::string& path, std::size_t max_bytes, const char* kind) {
  FileBytes f = read_regular_file(path, max_bytes, kind);
  if (!f.error.empty()) throw AssetError(f.error);
  return std::move(f.bytes);
}

std::vector<TextLine> tokenize(const std::string& text) {
  std::vector<TextLine> lines;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    if (auto hash = raw.find('#'); hash != std::string::npos) raw.resize(hash);
    std::istringstream words(raw);
    TextLine line{number, {}};
    for (std::string w; words >> w;) line.tokens.push_back(w);
    if (!line.tokens.empty()) lines.push_back(std::move(line));
  }
  return lines;
}

std::string shown(const std::string& token) {
  constexpr std::size_t kMax = 24;
  std::string out;
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (token.size() > kMax) out += "...";
  return out;
}

bool name_below_folder(const std::string& name) {
  if (name.empty() || name.front() == '/' || name.size() > 255) return false;
  for (const auto& part : std::filesystem::path(name))
    if (part == ".." || part == ".") return false;
  for (char c : name)
    if (static_cast<unsigned char>(c) < 0x20 || c == '\\') return false;
  return true;
}

void fail(const std::string& source, int line, const std::string& message) {
  // Line 0 is the file as a whole (a record that is missing): no line to name.
  if (line <= 0) throw AssetError(source + ": " + message);
  throw AssetError(source + ":" + std::to_string(line) + ": " + message);
}

double parse_number(const std::string& token, const std::string& source, int line, const std::string& what) {
  double value = 0.0;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || !std::isfinite(value)) {
    fail(source, line, what + " '" + shown(token) + "' is not a finite number");
  }
  return value;
}

int parse_int(const std::string& token, const std::string& source, int line, const std::string& what) {
  int value = 0;
  auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size()) {
    fail(source, line, what + " '" + shown(token) + "' is not an integer");
  }
  return value;
}

void Record::expect(std::size_t lo, std::size_t hi) const {
  const std::size_t n = values();
  if (n < lo || n > hi) {
    fail("'" + shown(key()) + "' takes " +
         (lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi)) + " values, got " +
         std::to_string(n));
  }
}

double Record::num(std::size_t i, const std::string& what) const {
  return parse_number(token(i), source_, line_.number, what);
}

double Record::positive(std::size_t i, const std::string& what) const {
  const double v = num(i, what);
  if (v <= 0.0) fail(what + " must be positive, got " + token(i));
  return v;
}

double Record::in_range(std::size_t i, const std::string& what, double lo, double hi) const {
  const double v = num(i, what);
  if (!(v >= lo && v <= hi)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " must be %g to %g, got ", lo, hi);
    fail(what + buf + shown(token(i)));
  }
  return v;
}

int Record::integer(std::size_t i, const std::string& what) const {
  return parse_int(token(i), source_, line_.number, what);
}

const std::string& Record::name(std::size_t i) const {
  const std::string& n = token(i);
  if (n.size() > 64) fail("a name is at most 64 bytes");
  for (unsigned char c : n) {
    if (c < 0x20 || c == 0x7f) fail("a name holds a control character: '" + shown(n) + "'");
  }
  return n;
}

void Record::fail(const std::string& message) const {
  detail::fail(source_, line_.number, message);
}

}  // namespace kenka::detail
