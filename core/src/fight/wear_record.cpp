#include "kenka/wear_record.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kenka {

namespace {

bool rising(const std::vector<WearSpot>& spots) {
  for (std::size_t i = 1; i < spots.size(); ++i) {
    if (!(spots[i - 1].bin < spots[i].bin)) return false;
  }
  return true;
}

const auto kBinBelow = [](const WearSpot& w, std::int64_t bin) { return w.bin < bin; };
template <typename Block>
bool key_below(const Block& b, std::int64_t key) {
  return b.key < key;
}

}  // namespace

void WearRecord::clear() {
  blocks_.clear();
  size_ = 0;
}

void WearRecord::refresh(Block& b) {
  double most = -std::numeric_limits<double>::infinity();
  for (const WearSpot& w : b.spots) {
    most = std::max(most, std::isnan(w.worn_m3) ? std::numeric_limits<double>::infinity() : w.worn_m3);
  }
  b.most_m3 = most;
}

bool WearRecord::assign(std::vector<WearSpot> spots) {
  clear();
  if (!rising(spots)) return false;
  for (const WearSpot& w : spots) {
    if (blocks_.empty() || blocks_.back().key != key_of(w.bin)) blocks_.push_back({key_of(w.bin), 0.0, {}});
    blocks_.back().spots.push_back(w);
  }
  for (Block& b : blocks_) refresh(b);
  size_ = spots.size();
  return true;
}

void WearRecord::put(const WearSpot& spot) {
  replace(spot.bin, spot.bin, {spot});
}

void WearRecord::spots_in(std::int64_t b0, std::int64_t b1, std::vector<WearSpot>& out) const {
  out.clear();
  const std::int64_t k0 = key_of(b0), k1 = key_of(b1);
  auto b = std::lower_bound(blocks_.begin(), blocks_.end(), k0, key_below<Block>);
  for (; b != blocks_.end() && b->key <= k1; ++b) {
    for (auto w = std::lower_bound(b->spots.begin(), b->spots.end(), b0, kBinBelow);
         w != b->spots.end() && w->bin <= b1; ++w) {
      out.push_back(*w);
    }
  }
}

void WearRecord::replace(std::int64_t b0, std::int64_t b1, const std::vector<WearSpot>& stretch) {
  if (b1 < b0) return;
  const std::int64_t k1 = key_of(b1);
  // The blocks from b0's on and the stretch's spots walked together, key by key: each block the
  // range touches has its spots in the range swapped for the stretch's of its key; a key only
  // the stretch has gets a new block; a block left empty goes.
  std::size_t at = static_cast<std::size_t>(
      std::lower_bound(blocks_.begin(), blocks_.end(), key_of(b0), key_below<Block>) - blocks_.begin());
  std::size_t s = 0;
  for (;;) {
    const bool block = at < blocks_.size() && blocks_[at].key <= k1;
    const bool fresh = s < stretch.size();
    if (!block && !fresh) break;
    const std::int64_t key = !fresh   ? blocks_[at].key
                             : !block ? key_of(stretch[s].bin)
                                      : std::min(blocks_[at].key, key_of(stretch[s].bin));
    std::size_t s_end = s;
    while (s_end < stretch.size() && key_of(stretch[s_end].bin) == key) ++s_end;
    const auto from = stretch.begin() + static_cast<std::ptrdiff_t>(s),
               to = stretch.begin() + static_cast<std::ptrdiff_t>(s_end);
    s = s_end;
    if (!block || blocks_[at].key != key) {
      blocks_.insert(blocks_.begin() + static_cast<std::ptrdiff_t>(at), Block{key, 0.0, {from, to}});
      refresh(blocks_[at]);
      size_ += blocks_[at].spots.size();
      ++at;
      continue;
    }
    std::vector<WearSpot>& spots = blocks_[at].spots;
    const auto first = std::lower_bound(spots.begin(), spots.end(), b0, kBinBelow);
    const auto last = std::lower_bound(first, spots.end(), b1 + 1, kBinBelow);
    const auto out = static_cast<std::size_t>(last - first), in = static_cast<std::size_t>(to - from);
    if (out == 0 && in == 0) {
      ++at;
      continue;
    }
    size_ = size_ - out + in;
    if (out == in) {
      std::copy(from, to, first);  // in place
    } else {
      spots.insert(spots.erase(first, last), from, to);
    }
    if (spots.empty()) {
      blocks_.erase(blocks_.begin() + static_cast<std::ptrdiff_t>(at));
      continue;
    }
    refresh(blocks_[at]);
    ++at;
  }
}

}  // namespace kenka
