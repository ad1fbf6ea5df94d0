#include "io/zstd_frame.hpp"

#include <zstd.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

namespace kenka::detail {

namespace {

struct FreeCCtx {
  void operator()(ZSTD_CCtx* c) const { ZSTD_freeCCtx(c); }
};
struct FreeDCtx {
  void operator()(ZSTD_DCtx* d) const { ZSTD_freeDCtx(d); }
};

void check(std::size_t rc, const char* what) {
  if (ZSTD_isError(rc)) throw std::runtime_error(std::string("zstd: ") + what + ": " + ZSTD_getErrorName(rc));
}

}  // namespace

std::string zstd_compress(const std::string& src, const std::string& prefix, int level) {
  std::unique_ptr<ZSTD_CCtx, FreeCCtx> c(ZSTD_createCCtx());
  if (!c) throw std::bad_alloc();
  check(ZSTD_CCtx_setParameter(c.get(), ZSTD_c_compressionLevel, level), "level");
  check(ZSTD_CCtx_setParameter(c.get(), ZSTD_c_contentSizeFlag, 1), "content size");
  check(ZSTD_CCtx_setParameter(c.get(), ZSTD_c_checksumFlag, 0), "checksum");  // the chunk's CRC covers it
  if (!prefix.empty()) {
    if (prefix.size() + src.size() > kMaxDeltaWindowBytes) throw std::length_error("zstd: a delta beyond its window");
    // The window covers the base and the frame, so that a match may reach back to any byte of
    // the base; long-distance matching finds the base's long unchanged runs (what zstd's own
    // --patch-from turns on).
    int window_log = 10;  // ZSTD_WINDOWLOG_ABSOLUTEMIN, which zstd.h keeps to static linking
    while ((std::size_t{1} << window_log) < prefix.size() + src.size()) ++window_log;
    check(ZSTD_CCtx_setParameter(c.get(), ZSTD_c_windowLog, window_log), "window");
    check(ZSTD_CCtx_setParameter(c.get(), ZSTD_c_enableLongDistanceMatching, 1), "long distance matching");
    check(ZSTD_CCtx_refPrefix(c.get(), prefix.data(), prefix.size()), "prefix");
  }
  std::string out(ZSTD_compressBound(src.size()), '\0');
  const std::size_t n = ZSTD_compress2(c.get(), out.data(), out.size(), src.data(), src.size());
  check(n, "compress");
  out.resize(n);
  return out;
}

std::string zstd_decompress(const char* src, std::size_t n, std::uint64_t raw_bytes, const std::string& prefix,
                            std::string& out) {
  out.clear();
  if (ZSTD_findFrameCompressedSize(src, n) != n) return "not one whole zstd frame";
  const unsigned long long content = ZSTD_getFrameContentSize(src, n);
  if (content == ZSTD_CONTENTSIZE_ERROR) return "not a zstd frame";
  if (content == ZSTD_CONTENTSIZE_UNKNOWN) return "a zstd frame that does not say its size";
  if (content != raw_bytes)
    return "a zstd frame of " + std::to_string(content) + " bytes where the chunk says " + std::to_string(raw_bytes);
  std::unique_ptr<ZSTD_DCtx, FreeDCtx> d(ZSTD_createDCtx());
  if (!d) throw std::bad_alloc();
  if (!prefix.empty() && ZSTD_isError(ZSTD_DCtx_refPrefix(d.get(), prefix.data(), prefix.size())))
    return "its base cannot be used";
  out.resize(static_cast<std::size_t>(raw_bytes));
  // Single-shot into a buffer of the stated size: zstd writes the frame straight into it and
  // never allocates a window of the frame's choosing.
  const std::size_t got = ZSTD_decompressDCtx(d.get(), out.data(), out.size(), src, n);
  if (ZSTD_isError(got)) {
    out.clear();
    return std::string("a corrupt zstd frame (") + ZSTD_getErrorName(got) + ")";
  }
  if (got != raw_bytes) {
    out.clear();
    return "a zstd frame that came to " + std::to_string(got) + " bytes, not " + std::to_string(raw_bytes);
  }
  return "";
}

}  // namespace kenka::detail
