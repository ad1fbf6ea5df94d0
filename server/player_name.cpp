#include "server/player_name.hpp"

namespace kenka::server {

namespace {

// The length of the UTF-8 sequence at `s[i]` (RFC 3629: no overlong forms, no surrogates,
// nothing past U+10FFFF), or 0 where it is not one.
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const auto cont = [&](std::size_t k) { return i + k < s.size() && (b(k) & 0xc0) == 0x80; };
  const unsigned char c = b(0);
  if (c < 0x80) return 1;
  if (c >= 0xc2 && c <= 0xdf) return cont(1) ? 2 : 0;
  if (c >= 0xe0 && c <= 0xef) {
    if (!cont(1) || !cont(2)) return 0;
    if (c == 0xe0 && b(1) < 0xa0) return 0;   // overlong
    if (c == 0xed && b(1) >= 0xa0) return 0;  // a surrogate
    return 3;
  }
  if (c >= 0xf0 && c <= 0xf4) {
    if (!cont(1) || !cont(2) || !cont(3)) return 0;
    if (c == 0xf0 && b(1) < 0x90) return 0;   // overlong
    if (c == 0xf4 && b(1) >= 0x90) return 0;  // past U+10FFFF
    return 4;
  }
  return 0;
}

}  // namespace

SaneName sanitise_name(std::string_view raw, std::size_t max_bytes) {
  SaneName out;
  std::string& n = out.name;
  for (std::size_t i = 0; i < raw.size();) {
    const std::size_t len = utf8_length(raw, i);
    if (len == 0) {
      n.push_back('?');
      out.changed = true;
      ++i;
      continue;
    }
    if (len == 1) {
      const unsigned char c = static_cast<unsigned char>(raw[i]);
      if (c < 0x20 || c == 0x7f || c == '|') {
        n.push_back('_');
        out.changed = true;
      } else {
        n.push_back(static_cast<char>(c));
      }
    } else if (len == 2 && static_cast<unsigned char>(raw[i]) == 0xc2 &&
               static_cast<unsigned char>(raw[i + 1]) < 0xa0) {
      n.push_back('_');  // C1 controls (U+0080..U+009F): a terminal acts on them too
      out.changed = true;
    } else {
      n.append(raw.substr(i, len));
    }
    i += len;
  }
  const std::size_t first = n.find_first_not_of(' ');
  const std::size_t last = n.find_last_not_of(' ');
  const std::string trimmed = first == std::string::npos ? std::string() : n.substr(first, last - first + 1);
  if (trimmed.size() != n.size()) out.changed = true;
  n = trimmed;
  if (n.size() > max_bytes) {
    std::size_t cut = max_bytes;
    while (cut > 0 && (static_cast<unsigned char>(n[cut]) & 0xc0) == 0x80) --cut;  // not inside a character
    n.resize(cut);
    out.changed = true;
  }
  return out;
}

}  // namespace kenka::server
