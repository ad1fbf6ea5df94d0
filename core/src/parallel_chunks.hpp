// Deterministic data parallelism for the wind solver: work is cut into a fixed number of chunks
// that does not depend on the thread count, chunk c goes to thread c mod threads, and anything
// summed is summed per chunk and then over the chunks in order. So 1 or 2 threads give
// bit-identical results (the rule), and the threads only decide who does which chunk.
#pragma once

#include <functional>
#include <thread>
#include <vector>

namespace kenka::detail {

inline int chunk_count(std::size_t items) {
  constexpr std::size_t kChunk = 4096;
  return static_cast<int>((items + kChunk - 1) / kChunk);
}

inline void chunk_range(std::size_t items, int chunks, int c, std::size_t& begin, std::size_t& end) {
  begin = items * static_cast<std::size_t>(c) / static_cast<std::size_t>(chunks);
  end = items * static_cast<std::size_t>(c + 1) / static_cast<std::size_t>(chunks);
}

// Runs fn(begin, end, chunk) over [0, items) in chunk_count(items) chunks on `threads` threads.
inline void parallel_chunks(int threads, std::size_t items,
                            const std::function<void(std::size_t, std::size_t, int)>& fn) {
  const int chunks = std::max(1, chunk_count(items));
  auto work = [&](int t, int stride) {
    for (int c = t; c < chunks; c += stride) {
      std::size_t b, e;
      chunk_range(items, chunks, c, b, e);
      fn(b, e, c);
    }
  };
  // Starting a thread costs tens of microseconds: small loops stay on one.
  constexpr int kChunksPerThread = 8;
  const int n = std::max(1, std::min(threads, chunks / kChunksPerThread));
  if (n == 1) {
    work(0, 1);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(n - 1);
  for (int t = 1; t < n; ++t) pool.emplace_back(work, t, n);
  work(0, n);
  for (auto& th : pool) th.join();
}

// Sum of per-chunk partial sums, in chunk order.
inline double ordered_sum(const std::vector<double>& partial) {
  double s = 0.0;
  for (double p : partial) s += p;
  return s;
}

}  // namespace kenka::detail
