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

}  // namespace

void WearRecord::clear() {
  spots_.clear();
  blocks_.clear();
}

bool WearRecord::assign(std::vector<WearSpot> spots) {
  clear();
  if (!rising(spots)) return false;
  spots_ = std::move(spots);
  if (!spots_.empty()) refresh(key_of(spots_.front().bin), key_of(spots_.back().bin));
  return true;
}

void WearRecord::put(const WearSpot& spot) {
  const auto at = std::lower_bound(spots_.begin(), spots_.end(), spot.bin,
                                   [](const WearSpot& w, std::int64_t bin) { return w.bin < bin; });
  const auto first = static_cast<std::size_t>(at - spots_.begin());
  const std::size_t last = at != spots_.end() && at->bin == spot.bin ? first + 1 : first;
  replace(first, last, {spot});
}

void WearRecord::replace(std::size_t first, std::size_t last, const std::vector<WearSpot>& stretch) {
  if (first == last && stretch.empty()) return;
  // The keys whose spots change: those of the spots taken out and of those put in.
  std::int64_t lo = std::numeric_limits<std::int64_t>::max(), hi = std::numeric_limits<std::int64_t>::min();
  auto cover = [&](std::int64_t bin) {
    lo = std::min(lo, key_of(bin));
    hi = std::max(hi, key_of(bin));
  };
  if (first < last) {
    cover(spots_[first].bin);
    cover(spots_[last - 1].bin);
  }
  if (!stretch.empty()) {
    cover(stretch.front().bin);
    cover(stretch.back().bin);
  }
  if (stretch.size() == last - first) {
    std::copy(stretch.begin(), stretch.end(), spots_.begin() + static_cast<std::ptrdiff_t>(first));  // in place
  } else {
    const auto at = spots_.erase(spots_.begin() + static_cast<std::ptrdiff_t>(first),
                                 spots_.begin() + static_cast<std::ptrdiff_t>(last));
    spots_.insert(at, stretch.begin(), stretch.end());
  }
  refresh(lo, hi);
}

std::size_t WearRecord::first_of_block(std::int64_t key, std::size_t from) const {
  const std::int64_t bin = key * (std::int64_t{1} << kBlockShift);  // the key's smallest bin
  return static_cast<std::size_t>(std::lower_bound(spots_.begin() + static_cast<std::ptrdiff_t>(from), spots_.end(),
                                                   bin, [](const WearSpot& w, std::int64_t b) { return w.bin < b; }) -
                                  spots_.begin());
}

void WearRecord::refresh(std::int64_t lo, std::int64_t hi) {
  // The blocks of keys lo..hi out, then made again from their spots and put back in their place.
  const auto by_key = [](const Block& b, std::int64_t key) { return b.key < key; };
  const auto b0 = std::lower_bound(blocks_.begin(), blocks_.end(), lo, by_key);
  const auto b1 = std::lower_bound(b0, blocks_.end(), hi + 1, by_key);
  thread_local std::vector<Block> fresh;  // a tick should not allocate
  fresh.clear();
  for (std::size_t at = first_of_block(lo, 0); at < spots_.size() && key_of(spots_[at].bin) <= hi; ++at) {
    const std::int64_t key = key_of(spots_[at].bin);
    const double worn = spots_[at].worn_m3;
    const double most = std::isnan(worn) ? std::numeric_limits<double>::infinity() : worn;
    if (fresh.empty() || fresh.back().key != key) {
      fresh.push_back({key, most});
    } else {
      fresh.back().most_m3 = std::max(fresh.back().most_m3, most);
    }
  }
  const auto at = blocks_.erase(b0, b1);
  blocks_.insert(at, fresh.begin(), fresh.end());
}

}  // namespace kenka
