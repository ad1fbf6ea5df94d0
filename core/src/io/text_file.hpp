// Private helpers for the core's line-based asset files: read a whole file, split it into
// tokens, parse numbers strictly. Errors name the source and the line.
#pragma once

#include <string>
#include <vector>

namespace kenka::detail {

struct TextLine {
  int number = 0;                   // 1-based line number in the file
  std::vector<std::string> tokens;  // whitespace-separated; comments (#...) removed
};

// Reads `path`, which must be a regular file of at most `max_bytes` (io/regular_file.hpp);
// throws AssetError naming the path and the reason otherwise. `kind`: "a kite file", ...
std::string read_text_file(const std::string& path, std::size_t max_bytes, const char* kind);
// Non-empty, non-comment lines of `text`.
std::vector<TextLine> tokenize(const std::string& text);
// Parses a finite double; throws AssetError "source:line: <what> '<token>' is not a number".
double parse_number(const std::string& token, const std::string& source, int line, const std::string& what);
int parse_int(const std::string& token, const std::string& source, int line, const std::string& what);
// Throws AssetError "source:line: message", or "source: message" for line 0 (the file as a
// whole: a record that is missing).
[[noreturn]] void fail(const std::string& source, int line, const std::string& message);
// A file an asset names beside it (a terrain's height map, a design's texture): a relative path
// below the asset's folder, never above it nor absolute, no `.` or `..` part, no control byte
// or backslash, at most 255 bytes. A shared asset must not make kenka read /etc/shadow or
// /dev/zero.
bool name_below_folder(const std::string& name);
// A token of the file as an error shows it: at most 24 bytes, anything but printable ASCII as
// \xNN, so that a message never carries more of a file than a word of it (a replay that names
// /etc/passwd as its arena must not print the file's first line), nor a terminal's escapes.
std::string shown(const std::string& token);

// One record of an asset file: its key and values, with checks that fail naming the line.
class Record {
 public:
  Record(const TextLine& line, const std::string& source) : line_(line), source_(source) {}
  const std::string& key() const { return line_.tokens[0]; }
  const std::string& token(std::size_t i) const { return line_.tokens[i]; }
  std::size_t values() const { return line_.tokens.size() - 1; }
  int number() const { return line_.number; }
  // Fails unless the record has lo..hi values.
  void expect(std::size_t lo, std::size_t hi) const;
  void expect(std::size_t count) const { expect(count, count); }
  double num(std::size_t i, const std::string& what) const;
  double positive(std::size_t i, const std::string& what) const;
  // A number in [lo, hi]: fails "what must be lo to hi, got TOKEN" otherwise.
  double in_range(std::size_t i, const std::string& what, double lo, double hi) const;
  int integer(std::size_t i, const std::string& what) const;
  // A name: 1 to 64 bytes, no control characters (it is printed to terminals and logs).
  const std::string& name(std::size_t i) const;
  [[noreturn]] void fail(const std::string& message) const;

 private:
  const TextLine& line_;
  const std::string& source_;
};

}  // namespace kenka::detail
