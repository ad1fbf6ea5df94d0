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

// Reads `path`; throws AssetError naming the path when it cannot be read.
std::string read_text_file(const std::string& path);
// Non-empty, non-comment lines of `text`.
std::vector<TextLine> tokenize(const std::string& text);
// Parses a finite double; throws AssetError "source:line: <what> '<token>' is not a number".
double parse_number(const std::string& token, const std::string& source, int line, const std::string& what);
int parse_int(const std::string& token, const std::string& source, int line, const std::string& what);
[[noreturn]] void fail(const std::string& source, int line, const std::string& message);

}  // namespace kenka::detail
