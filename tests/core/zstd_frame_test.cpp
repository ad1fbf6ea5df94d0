// Replays' zstd frames (issue #34, io/zstd_frame.*): a delta against its base comes back whole
// and small; a frame is taken only for the size its chunk states, so no frame can make the
// reader allocate more than that; anything but one whole frame is refused.
#include "io/zstd_frame.hpp"

#include <gtest/gtest.h>
#include <zstd.h>

#include <string>

#include "kenka/rng.hpp"

namespace kenka::detail {
namespace {

std::string noise(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng.next() & 0xff);
  return s;
}

TEST(ZstdFrame, ADeltaAgainstItsBaseComesBackWholeAndSmall) {
  // 1 MB of noise (incompressible on its own), then the same with 1 % of it changed.
  const std::string base = noise(1 << 20, 1);
  std::string next = base;
  for (std::size_t i = 0; i < next.size(); i += 100) next[i] ^= 0x55;
  const std::string alone = zstd_compress(next, {}, 3), delta = zstd_compress(next, base, 3);
  EXPECT_GT(alone.size(), next.size() * 99 / 100);  // noise does not compress
  EXPECT_LT(delta.size(), next.size() / 10);        // but against its base it is the changes
  std::string back;
  EXPECT_EQ(zstd_decompress(delta.data(), delta.size(), next.size(), base, back), "");
  EXPECT_EQ(back, next);
  // Against another base the same frame is not the same bytes (or not a frame at all).
  std::string other;
  const std::string why = zstd_decompress(delta.data(), delta.size(), next.size(), noise(1 << 20, 2), other);
  EXPECT_TRUE(!why.empty() || other != next);
}

TEST(ZstdFrame, AFrameIsTakenOnlyForTheSizeItsChunkStates) {
  const std::string zeros(64u << 20, '\0');
  const std::string frame = zstd_compress(zeros, {}, 3);
  EXPECT_LT(frame.size(), 8192u);  // 64 MiB of zeros in a few kB: what a bomb looks like
  std::string out;
  EXPECT_EQ(zstd_decompress(frame.data(), frame.size(), 6240, {}, out),
            "a zstd frame of 67108864 bytes where the chunk says 6240");
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(zstd_decompress(frame.data(), frame.size(), zeros.size(), {}, out), "");
  EXPECT_EQ(out, zeros);
}

TEST(ZstdFrame, AnythingButOneWholeFrameIsRefused) {
  const std::string data = noise(4096, 3);
  const std::string frame = zstd_compress(data, {}, 3);
  std::string out;
  EXPECT_EQ(zstd_decompress(frame.data(), frame.size() - 1, data.size(), {}, out), "not one whole zstd frame");
  const std::string two = frame + frame;
  EXPECT_EQ(zstd_decompress(two.data(), two.size(), data.size(), {}, out), "not one whole zstd frame");
  const std::string junk = "not zstd at all";
  EXPECT_EQ(zstd_decompress(junk.data(), junk.size(), 4, {}, out), "not one whole zstd frame");
  // A frame that does not say its size (a stream's, written without one).
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_contentSizeFlag, 0);
  std::string unsized(ZSTD_compressBound(data.size()), '\0');
  unsized.resize(ZSTD_compress2(c, unsized.data(), unsized.size(), data.data(), data.size()));
  ZSTD_freeCCtx(c);
  EXPECT_EQ(zstd_decompress(unsized.data(), unsized.size(), data.size(), {}, out),
            "a zstd frame that does not say its size");
  // Its bytes changed in the middle: zstd's own checks, or a different size, refuse it; if
  // neither can tell, the chunk's CRC and the State's own checks are what stand.
  std::string changed = zstd_compress(std::string(100000, 'a') + data, {}, 3);
  changed[changed.size() / 2] ^= 0x7f;
  const std::string why = zstd_decompress(changed.data(), changed.size(), 100000 + data.size(), {}, out);
  EXPECT_TRUE(!why.empty() || out != std::string(100000, 'a') + data);
}

}  // namespace
}  // namespace kenka::detail
