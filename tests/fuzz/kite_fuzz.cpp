// Kite designs (issue #34): parse_kite_design on a .kite file's text (assets/kites/README.md),
// then build_kite_model on what it accepted, where extreme but finite values are said to go
// wrong later. An AssetError from either is the design refused, a correct outcome; anything else
// is a finding. No flight is run: a design that is accepted and then flies to NaN is not looked
// for here.
#include <cstddef>
#include <cstdint>
#include <string>

#include "kenka/asset_error.hpp"
#include "kenka/kite_design.hpp"
#include "kenka/kite_model.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const kenka::KiteDesign d = kenka::parse_kite_design(std::string(reinterpret_cast<const char*>(data), size), "fuzz.kite");
    const kenka::KiteModel m = kenka::build_kite_model(d);
    volatile double mass = m.mass_kg;
    (void)mass;
    kenka::fuzz::note("kite built");
  } catch (const kenka::AssetError& e) {
    kenka::fuzz::note(std::string("kite refused: ") + e.what());
  }
  return 0;
}
