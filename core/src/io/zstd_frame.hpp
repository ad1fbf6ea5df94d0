// zstd frames for a replay's version-2 chunks (docs/replay-format.md): inputs on their own, and
// keyframes either on their own or as a delta against the keyframe before them, with that
// keyframe as zstd's prefix (a single-use dictionary, `ZSTD_CCtx_refPrefix`): the wind changes
// throughout between keyframes, but most of the rest (the lines' wear above all) does not.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace kenka::detail {

// The largest window a delta may need (prefix and frame together): 128 MiB, zstd's own default
// limit for streaming decoders (ZSTD_WINDOWLOG_LIMIT_DEFAULT, zstd.h). A keyframe whose base and itself
// would be larger is written on its own.
constexpr std::size_t kMaxDeltaWindowBytes = std::size_t{1} << 27;

// `src` as one zstd frame at `level`, with its content size in the frame header; against
// `prefix` where it is not empty (its size plus src's at most kMaxDeltaWindowBytes).
std::string zstd_compress(const std::string& src, const std::string& prefix, int level);

// One whole zstd frame of `n` bytes at `src` back into `out`, which must come to exactly
// `raw_bytes` (the chunk says how many: nothing larger is ever allocated, so a frame that
// claims more, or expands to more, is refused rather than followed). `prefix` as written.
// Returns "" or what is wrong with the frame.
std::string zstd_decompress(const char* src, std::size_t n, std::uint64_t raw_bytes, const std::string& prefix,
                            std::string& out);

}  // namespace kenka::detail
