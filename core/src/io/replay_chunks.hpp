// The replay file's framing, shared by its writer (io/replay.cpp) and reader
// (io/replay_reader.cpp): the mark, the chunk types, the checksum and the caps a reader holds a
// chunk to (docs/replay-format.md).
#pragma once

#include <cstddef>
#include <cstdint>

namespace kenka::detail {

constexpr char kReplayMagic[8] = {'K', 'E', 'N', 'K', 'A', 'R', 'P', 'L'};
enum ReplayChunkType : std::uint32_t {
  kHeaderChunk = 1,
  kInputsChunk = 2,
  kHashChunk = 3,
  kKeyframeChunk = 4,
  kEndChunk = 5,
  kTextureChunk = 6  // version 3
};
constexpr std::uint32_t kMaxChunkBytes = 256u << 20;        // 256 MiB: anything larger is corrupt
constexpr std::uint64_t kMaxKeyframeRawBytes = 256u << 20;  // a keyframe decompressed
constexpr std::uint32_t kMaxTicksPerChunk = 7200;           // a minute of inputs (the writer: a second)
constexpr std::size_t kInputBytes = 52;                     // a player's input of a tick, as stored
// A keyframe's form in version 2.
enum KeyframeForm : std::uint8_t { kFullKeyframe = 0, kDeltaKeyframe = 1 };
// zstd's level for both: 3 (its default) made a 10 MB keyframe's delta in 60 ms on this
// project's 2-core machine; 6 saved 4 % more in three times the time (bench/RESULTS.md).
constexpr int kReplayZstdLevel = 3;

// CRC-32 (IEEE 802.3) of the bytes, going on from `crc`.
std::uint32_t crc32(const char* data, std::size_t n, std::uint32_t crc = 0);

}  // namespace kenka::detail
