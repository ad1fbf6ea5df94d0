#include "cli/args.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "kenka/output_file.hpp"

namespace kenka::cli {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& valued,
           const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
    std::string name = a.substr(2), value;
    bool inline_value = false;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    if (flags.count(name)) {
      if (inline_value) throw UsageError("--" + name + " takes no value");
      values_[name] = "1";
    } else if (valued.count(name)) {
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw UsageError("--" + name + " needs a value");
        value = argv[++i];
      }
      values_[name] = value;
    } else {
      throw UsageError("unknown option --" + name + " (see --help)");
    }
  }
}

std::string Args::str(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

double Args::num(const std::string& name, double fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  double v = 0.0;
  const auto& s = it->second;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) {
    throw UsageError("--" + name + " must be a number, got '" + s + "'");
  }
  return v;
}

long long Args::integer(const std::string& name, long long fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  long long v = 0;
  const auto& s = it->second;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) {
    throw UsageError("--" + name + " must be an integer, got '" + s + "'");
  }
  return v;
}

long long Args::integer_in(const std::string& name, long long fallback, long long lo, long long hi) const {
  const long long v = integer(name, fallback);
  if (v < lo || v > hi) {
    throw UsageError("--" + name + " must be " + std::to_string(lo) + " to " + std::to_string(hi));
  }
  return v;
}

long long Args::integer_at_least(const std::string& name, long long fallback, long long lo) const {
  const long long v = integer(name, fallback);
  if (v < lo) throw UsageError("--" + name + " must be >= " + std::to_string(lo));
  return v;
}

double Args::num_in(const std::string& name, double fallback, double lo, double hi, const char* unit) const {
  const double v = num(name, fallback);
  if (!(v >= lo && v <= hi)) {
    const auto g = [](double x) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", x);
      return std::string(buf);
    };
    throw UsageError("--" + name + " must be " + g(lo) + " to " + g(hi) + (*unit ? " " : "") + unit + ", got '" +
                     str(name, "") + "'");
  }
  return v;
}

std::vector<std::string> Args::list(const std::string& name, const std::string& fallback) const {
  const std::string text = str(name, fallback);
  std::vector<std::string> items = split_list(text);
  if (items.empty() || text.back() == ',' ||
      std::any_of(items.begin(), items.end(), [](const std::string& i) { return i.empty(); })) {
    throw UsageError("--" + name + " wants a comma-separated list with no empty item, got '" + text + "'");
  }
  return items;
}

double parse_coating(const std::string& item) {
  double v = 0.0;
  auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
  if (item.empty() || ec != std::errc() || p != item.data() + item.size() || !(v >= 0.0 && v <= 1.0)) {
    throw UsageError("--manja: '" + item + "' is not a coating from 0 to 1");
  }
  return v;
}

std::vector<WindChange> parse_turns(const std::string& text, double speed_m_s, double offset_s) {
  std::vector<WindChange> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double deg = 0, at = 0, ramp = 5.0;
    char tail = 0;
    const int got = std::sscanf(item.c_str(), "%lf@%lf:%lf%c", &deg, &at, &ramp, &tail);
    if (got < 2 || got > 3 || !std::isfinite(deg) || !std::isfinite(at) || !(at >= 0.0) || !(ramp >= 0.0) ||
        (!out.empty() && at + offset_s < out.back().time_s)) {
      throw UsageError("--turn wants DEG@SECONDS[:RAMP], in time order, comma separated; got '" + item + "'");
    }
    out.push_back({at + offset_s, ramp, speed_m_s, deg});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

void require_writable(const std::string& option, const std::string& path) {
  std::string why;
  const OutputTarget target = output_target(path, why);
  if (target == OutputTarget::Refused) throw UsageError("--" + option + " " + why);
  if (target == OutputTarget::Stdout || target == OutputTarget::Fifo) return;
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, std::max<std::size_t>(slash, 1));
  if (::access(dir.c_str(), W_OK) != 0) throw UsageError("--" + option + " " + path + ": cannot write in " + dir);
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  return out;
}

bool parse_size(const std::string& text, int& width, int& height) {
  char x = 0, rest = 0;
  return std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &rest) == 3 && (x == 'x' || x == 'X');
}

void check_video_path(const std::string& path) {
  const auto ends = [&](const char* ext) { return path.size() > 4 && path.compare(path.size() - 4, 4, ext) == 0; };
  if (!ends(".mp4") && !ends(".avi"))
    throw UsageError("--out " + path + ": a video's name ends in .mp4 (H.264) or .avi (Motion JPEG)");
  require_writable("out", path);
}

void read_frame_options(const Args& a, int& width, int& height, double& fps) {
  if (a.has("size") && !parse_size(a.str("size", ""), width, height))
    throw UsageError("--size wants WxH, e.g. 1280x720");
  if (width < 16 || height < 16 || width > 7680 || height > 4320 || width % 2 || height % 2)
    throw UsageError("--size must be even, 16x16 to 7680x4320");
  fps = a.num("fps", fps);
  if (!(fps >= 1.0 && fps <= 120.0)) throw UsageError("--fps must be 1 to 120");
}

}  // namespace kenka::cli
