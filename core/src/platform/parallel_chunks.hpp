// Deterministic data parallelism for the wind solver: work is cut into a fixed number of chunks
// that does not depend on the thread count, chunk c goes to thread c mod threads, and anything
// summed is summed per chunk and then over the chunks in order. So 1 or 2 threads give
// bit-identical results (the rule), and the threads only decide who does which chunk.
// The threads are kept between calls (a multigrid cycle makes dozens of parallel loops a step,
// and starting a thread costs tens of microseconds).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <vector>

namespace kenka::detail {

// The most threads a loop is shared among (the pool's size; the wind takes 1..16).
constexpr int kMaxThreads = 16;

inline int chunk_count(std::size_t items) {
  constexpr std::size_t kChunk = 4096;
  return static_cast<int>((items + kChunk - 1) / kChunk);
}

inline void chunk_range(std::size_t items, int chunks, int c, std::size_t& begin, std::size_t& end) {
  begin = items * static_cast<std::size_t>(c) / static_cast<std::size_t>(chunks);
  end = items * static_cast<std::size_t>(c + 1) / static_cast<std::size_t>(chunks);
}

// Runs fn(t) on the calling thread (t = 0) and on up to threads - 1 helper threads of a pool
// kept for the life of the program, each helper that wakes in time taking part with its own
// t; returns when fn(0) is done and no helper is still inside fn. A helper may wake too late
// to take part at all: fn must share its work out itself (see below).
void run_on_threads(int threads, const std::function<void(int)>& fn);

// Runs fn(begin, end, chunk) over [0, items) cut into `chunks` fixed chunks, on up to `threads`
// threads. Each thread has a run of neighbouring chunks and claims them one at a time from its
// front; a thread done with its own takes what is left of the others' (on a busy machine a
// helper may be descheduled, and the caller then does its share). Runs, not chunks dealt out in
// turn: two threads writing interleaved chunks of a grid keep taking each other's cache lines
// (a Gauss-Seidel pass reads the planes on either side of its own). Since each chunk's work and
// partial results depend only on the chunk, not on who ran it, the results are the same whatever
// the number of threads and whoever ran what.
inline void parallel_chunks_of(int threads, std::size_t items, int chunks,
                               const std::function<void(std::size_t, std::size_t, int)>& fn) {
  chunks = std::max(1, chunks);
  const int n = std::max(1, std::min({threads, chunks, kMaxThreads}));
  auto run = [&](int c) {
    std::size_t b, e;
    chunk_range(items, chunks, c, b, e);
    fn(b, e, c);
  };
  if (n == 1) {
    for (int c = 0; c < chunks; ++c) run(c);
    return;
  }
  struct alignas(64) Run {  // a cache line each: the threads claim from their own
    std::atomic<int> next;
    int end;
  };
  Run runs[kMaxThreads];
  for (int t = 0; t < n; ++t) {
    runs[t].next.store(chunks * t / n, std::memory_order_relaxed);
    runs[t].end = chunks * (t + 1) / n;
  }
  run_on_threads(n, [&](int t) {
    for (int q = 0; q < n; ++q) {
      Run& own = runs[(t + q) % n];
      for (int c = own.next.fetch_add(1); c < own.end; c = own.next.fetch_add(1)) run(c);
    }
  });
}

// The same with chunks of about 4096 items; small loops stay on one thread.
inline void parallel_chunks(int threads, std::size_t items,
                            const std::function<void(std::size_t, std::size_t, int)>& fn) {
  const int chunks = std::max(1, chunk_count(items));
  constexpr int kChunksPerThread = 4;
  parallel_chunks_of(std::min(threads, std::max(1, chunks / kChunksPerThread)), items, chunks, fn);
}

// Sum of per-chunk partial sums, in chunk order.
inline double ordered_sum(const std::vector<double>& partial) {
  double s = 0.0;
  for (double p : partial) s += p;
  return s;
}

}  // namespace kenka::detail
