// A small strict option parser for the kenka subcommands: --name value or --name=value,
// flags without values; every problem is a one-line UsageError naming the option.
#pragma once

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "kenka/wind_grid.hpp"

namespace kenka::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  // `valued`: options that take a value; `flags`: options that do not.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& valued, const std::set<std::string>& flags);
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string str(const std::string& name, const std::string& fallback) const;
  double num(const std::string& name, double fallback) const;
  long long integer(const std::string& name, long long fallback) const;
  // An integer in [lo, hi]; otherwise UsageError "--name must be lo to hi" (or ">= lo" when
  // there is no upper bound worth naming).
  long long integer_in(const std::string& name, long long fallback, long long lo, long long hi) const;
  long long integer_at_least(const std::string& name, long long fallback, long long lo) const;
  // A number in [lo, hi]; otherwise UsageError "--name must be lo to hi UNIT, got 'text'".
  double num_in(const std::string& name, double fallback, double lo, double hi, const char* unit = "") const;
  // "a,b,c": its items, none of them empty; UsageError naming the option otherwise.
  std::vector<std::string> list(const std::string& name, const std::string& fallback) const;

 private:
  std::map<std::string, std::string> values_;
};

// Parses "--turn DEG@S[:RAMP],..." into wind changes keeping `speed_m_s`, each `offset_s` later
// on the wind's clock; throws UsageError naming the bad item.
std::vector<WindChange> parse_turns(const std::string& text, double speed_m_s, double offset_s);

// "1280x720" -> 1280, 720; false when it is not WIDTHxHEIGHT.
bool parse_size(const std::string& text, int& width, int& height);

// For the commands that make video: --out names an .mp4 (H.264) or .avi (Motion JPEG) in a
// writable folder; --size WxH (even, 16x16 to 7680x4320) and --fps (1 to 120) as given or left.
// Throws UsageError naming the option.
void check_video_path(const std::string& path);
void read_frame_options(const Args& a, int& width, int& height, double& fps);

// "a,b,c" -> {"a", "b", "c"} (an option's list).
std::vector<std::string> split_list(const std::string& text);

// One item of --manja: a line's coating from 0 (bare) to 1 (full manja); UsageError otherwise.
double parse_coating(const std::string& item);

// Throws UsageError "--<option> <path>: cannot write in <dir>" unless the folder that would
// hold `path` is writable: said before a long run rather than after it.
void require_writable(const std::string& option, const std::string& path);

}  // namespace kenka::cli
