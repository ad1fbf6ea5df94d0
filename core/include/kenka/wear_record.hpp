// A line's wear along its own length (issue #4): the worn spots in order of material coordinate,
// and, kept as they change, the most worn spot of each stretch of 256 bins (kBlockShift). The
// search for a spot that may break (cut_lines.cpp) then reads only the stretches worn enough: a
// line let out through contacts lays a spot a millimetre, and in the standard match a record
// holds 20 000 of them after 40 s, which a scan of every spot each tick had made a seventh of the
// step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace kenka {

// Worn volume on a stretch of one line.
struct WearSpot {
  std::int64_t bin = 0;  // material coordinate / wear_bin_m
  double worn_m3 = 0.0;
  int last_cutter = -1;  // the flier whose line wore it last
};

class WearRecord {
 public:
  static constexpr int kBlockShift = 8;  // 256 bins a stretch: 0.256 m at the default 1 mm bin

  using const_iterator = std::vector<WearSpot>::const_iterator;
  const_iterator begin() const { return spots_.begin(); }
  const_iterator end() const { return spots_.end(); }
  std::size_t size() const { return spots_.size(); }
  bool empty() const { return spots_.empty(); }
  const WearSpot& operator[](std::size_t i) const { return spots_[i]; }
  const std::vector<WearSpot>& spots() const { return spots_; }

  void clear();
  // The record made of `spots`; false, leaving it empty, where their bins do not rise strictly.
  bool assign(std::vector<WearSpot> spots);
  // A spot put in its place by bin, replacing one of the same bin.
  void put(const WearSpot& spot);
  // Spots [first, last) replaced by `stretch`, whose bins rise strictly and fit between the
  // spots either side.
  void replace(std::size_t first, std::size_t last, const std::vector<WearSpot>& stretch);
  void swap(WearRecord& other) noexcept {
    spots_.swap(other.spots_);
    blocks_.swap(other.blocks_);
  }

  // Calls fn(spot) for the spots not worn less than `m3`, in the record's order, until it returns
  // true: the spots a scan of the whole record testing `worn_m3 < m3` would keep, in its order.
  template <typename Fn>
  void find_worn(double m3, Fn&& fn) const {
    std::size_t at = 0;
    for (const Block& b : blocks_) {
      if (b.most_m3 < m3) continue;  // every spot of the stretch is worn less
      at = first_of_block(b.key, at);
      for (; at < spots_.size() && key_of(spots_[at].bin) == b.key; ++at) {
        if (spots_[at].worn_m3 < m3) continue;
        if (fn(spots_[at])) return;
      }
    }
  }

 private:
  struct Block {
    std::int64_t key;  // bin >> kBlockShift
    double most_m3;    // its most worn spot's volume (+inf where one is NaN: never skipped)
  };
  static std::int64_t key_of(std::int64_t bin) { return bin >> kBlockShift; }  // floor, also below 0
  std::size_t first_of_block(std::int64_t key, std::size_t from) const;
  // The blocks with keys lo to hi worked out again from the spots.
  void refresh(std::int64_t lo, std::int64_t hi);

  std::vector<WearSpot> spots_;  // sorted by bin, one spot a bin
  std::vector<Block> blocks_;    // sorted by key, one for each key some spot has
};

}  // namespace kenka
