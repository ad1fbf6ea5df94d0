// The results spool's files (issue #36): a result as JSON, as ResultSpool::deliver reads one
// back (results/match_result.cpp, result_from_json), then written out again and read once more,
// which must give the same result. A parse error or std::invalid_argument is the file refused (it
// is moved aside), a correct outcome; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "results/match_result.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) {
    kenka::fuzz::note("not JSON");
    return 0;
  }
  try {
    const kenka::results::MatchResult r = kenka::results::result_from_json(j);
    const nlohmann::json again = kenka::results::to_json(r);
    if (kenka::results::to_json(kenka::results::result_from_json(again)) != again) __builtin_trap();
    (void)kenka::results::places_of(std::vector<double>(r.players.size(), 1.0));
    kenka::fuzz::note("result read");
  } catch (const std::invalid_argument& e) {
    kenka::fuzz::note(std::string("result refused: ") + e.what());
  }
  return 0;
}
