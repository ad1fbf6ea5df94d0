// The browser device's control messages (issue #34): parse_browser_control on one WebSocket
// text message from the player's page (client/browser_device.hpp), the page being untrusted.
// false with a reason is the message refused, a correct outcome; a reading it accepts must be
// finite and within the workspace; anything else is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "client/browser_device.hpp"
#include "kenka/haptics/input_devices.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  kenka::haptics::DeviceReading r;
  std::string why;
  if (kenka::client::parse_browser_control(std::string_view(reinterpret_cast<const char*>(data), size), r, why)) {
    // Accepted, so it must be what the header promises.
    const kenka::Vec3 half = kenka::haptics::no_force_limits().workspace_half_m;
    if (!r.position_m.allFinite() || r.buttons > 2) std::abort();
    for (int a = 0; a < 3; ++a)
      if (std::abs(r.position_m[a]) > half[a] * (1.0 + 1e-9)) std::abort();
    kenka::fuzz::note("taken");
  } else if (why.empty()) {
    std::abort();  // refused without saying why
  } else {
    kenka::fuzz::note("refused: " + why);
  }
  return 0;
}
