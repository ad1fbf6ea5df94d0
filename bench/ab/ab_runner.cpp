// Loads two builds of the core (ab_shim.cpp linked into each) and steps each one's standard
// match a simulated second at a time, in turn, which one goes first alternating: on a shared
// machine whose speed changes by up to 1.8x from hour to hour (bench/RESULTS.md), both builds
// then see the same moments, and their ratio holds where separate runs do not.
// Usage: ab_runner A.so B.so SECONDS PLAYERS|flight|wind (each build named after its file): the
// standard match with PLAYERS kites, kenka fly's flight, or the match's wind alone.
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

struct Build {
  void* (*make)(int) = nullptr;
  void* (*make_workload)() = nullptr;
  void (*second)(void*);
  std::uint64_t (*hash)(void*);
};

// `workload`: "" (the match), "flight_" or "wind_", the infix of the shim's functions.
Build load(const char* path, const std::string& workload) {
  void* lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    std::fprintf(stderr, "ab_runner: %s\n", dlerror());
    std::exit(2);
  }
  const std::string prefix = "kenka_ab_" + workload;
  Build b{};
  if (workload.empty()) {
    b.make = reinterpret_cast<void* (*)(int)>(dlsym(lib, "kenka_ab_make"));
  } else {
    b.make_workload = reinterpret_cast<void* (*)()>(dlsym(lib, (prefix + "make").c_str()));
  }
  b.second = reinterpret_cast<void (*)(void*)>(dlsym(lib, (prefix + "second").c_str()));
  b.hash = reinterpret_cast<std::uint64_t (*)(void*)>(dlsym(lib, (prefix + "hash").c_str()));
  if (!(b.make || b.make_workload) || !b.second || !b.hash) {
    std::fprintf(stderr, "ab_runner: %s has no %s* functions\n", path, prefix.c_str());
    std::exit(2);
  }
  return b;
}

// A build's name: its file's, less the directory and ".so".
std::string name(const std::string& path) {
  std::string n = path.substr(path.find_last_of('/') + 1);
  return n.size() > 3 && n.compare(n.size() - 3, 3, ".so") == 0 ? n.substr(0, n.size() - 3) : n;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: ab_runner A.so B.so SECONDS PLAYERS|flight|wind\n");
    return 2;
  }
  const std::string what = argv[4];
  const std::string workload = what == "flight" ? "flight_" : what == "wind" ? "wind_" : "";
  const Build build[2] = {load(argv[1], workload), load(argv[2], workload)};
  const int seconds = std::atoi(argv[3]), players = workload.empty() ? std::atoi(argv[4]) : 0;
  if (seconds < 1 || (workload.empty() && (players < 2 || players > 16))) {
    std::fprintf(stderr, "ab_runner: SECONDS must be 1 or more, PLAYERS 2 to 16 (or flight, wind)\n");
    return 2;
  }
  void* run[2];
  for (int v = 0; v < 2; ++v) run[v] = workload.empty() ? build[v].make(players) : build[v].make_workload();
  // The launch second, untimed (as BM_StandardMatch leaves it out; BM_StandardMatchFirstMinute
  // times it too): the runs compare the seconds after it.
  for (int v = 0; v < 2; ++v) build[v].second(run[v]);
  double total_s[2] = {0.0, 0.0};
  std::vector<double> ratio;
  for (int s = 0; s < seconds; ++s) {
    double took_s[2];
    for (int q = 0; q < 2; ++q) {
      const int v = s % 2 == 0 ? q : 1 - q;
      const double t0 = now_s();
      build[v].second(run[v]);
      took_s[v] = now_s() - t0;
      total_s[v] += took_s[v];
    }
    ratio.push_back(took_s[1] / took_s[0]);
  }
  std::sort(ratio.begin(), ratio.end());
  const std::size_t n = ratio.size();
  const std::string a = name(argv[1]), b = name(argv[2]);
  std::printf(
      "%s %.1f ms a simulated second, %s %.1f: %s/%s %.3f over the %d s, per second median %.3f (quartiles "
      "%.3f-%.3f)\n",
      a.c_str(), 1e3 * total_s[0] / seconds, b.c_str(), 1e3 * total_s[1] / seconds, b.c_str(), a.c_str(),
      total_s[1] / total_s[0], seconds, ratio[n / 2], ratio[n / 4], ratio[(3 * n) / 4]);
  const std::uint64_t ha = build[0].hash(run[0]), hb = build[1].hash(run[1]);
  std::printf("state hashes after %d s: %s %016llx, %s %016llx (%s)\n", seconds + 1, a.c_str(),
              static_cast<unsigned long long>(ha), b.c_str(), static_cast<unsigned long long>(hb),
              ha == hb ? "the same states" : "the runs went apart");
  return 0;
}
