// A line's wear along its own length (issue #4): the worn spots in order of material coordinate,
// kept in stretches of 256 bins (kBlockShift) each with its most worn spot. The search for a
// spot that may break (cut_lines.cpp) then reads only the stretches worn enough, and a deposit
// rewrites only its own stretches: a line let out through contacts lays a spot a millimetre, and
// in the standard match a record holds 20 000 of them after 40 s, which a scan of every spot each
// tick had made a seventh of the step, and moving the tail of a record kept as one array for
// each deposit's new spots 3.6 % of it over 150 s.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <vector>

namespace kenka {

// Worn volume on a stretch of one line.
struct WearSpot {
  std::int64_t bin = 0;  // material coordinate / wear_bin_m
  double worn_m3 = 0.0;
  int last_cutter = -1;  // the flier whose line wore it last
};

class WearRecord {
  struct Block {
    std::int64_t key = 0;         // bin >> kBlockShift
    double most_m3 = 0.0;         // its most worn spot's volume (+inf where one is NaN: never skipped)
    std::vector<WearSpot> spots;  // the stretch's spots, rising by bin; never empty
  };

 public:
  static constexpr int kBlockShift = 8;  // 256 bins a stretch: 0.256 m at the default 1 mm bin

  // The spots in order of their bins.
  class const_iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = WearSpot;
    using difference_type = std::ptrdiff_t;
    using pointer = const WearSpot*;
    using reference = const WearSpot&;
    const_iterator() = default;
    reference operator*() const { return (*blocks_)[block_].spots[spot_]; }
    pointer operator->() const { return &**this; }
    const_iterator& operator++() {
      if (++spot_ == (*blocks_)[block_].spots.size()) {
        ++block_;
        spot_ = 0;
      }
      return *this;
    }
    const_iterator operator++(int) {
      const_iterator was = *this;
      ++*this;
      return was;
    }
    bool operator==(const const_iterator& o) const { return block_ == o.block_ && spot_ == o.spot_; }

   private:
    friend class WearRecord;
    const_iterator(const std::vector<Block>* blocks, std::size_t block) : blocks_(blocks), block_(block) {}
    const std::vector<Block>* blocks_ = nullptr;
    std::size_t block_ = 0, spot_ = 0;
  };
  const_iterator begin() const { return {&blocks_, 0}; }
  const_iterator end() const { return {&blocks_, blocks_.size()}; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // A copy of every spot, in order.
  std::vector<WearSpot> spots() const { return {begin(), end()}; }

  void clear();
  // The record made of `spots`; false, leaving it empty, where their bins do not rise strictly.
  bool assign(std::vector<WearSpot> spots);
  // A spot put in its place by bin, replacing one of the same bin.
  void put(const WearSpot& spot);
  // The spots of bins b0 to b1 (into `out`, cleared first), in order.
  void spots_in(std::int64_t b0, std::int64_t b1, std::vector<WearSpot>& out) const;
  // The spots of bins b0 to b1 replaced by `stretch`, whose bins rise strictly within b0 to b1.
  void replace(std::int64_t b0, std::int64_t b1, const std::vector<WearSpot>& stretch);
  void swap(WearRecord& other) noexcept {
    blocks_.swap(other.blocks_);
    std::swap(size_, other.size_);
  }

  // Calls fn(spot) for the spots not worn less than `m3`, in the record's order, until it returns
  // true: the spots a scan of the whole record testing `worn_m3 < m3` would keep, in its order.
  template <typename Fn>
  void find_worn(double m3, Fn&& fn) const {
    for (const Block& b : blocks_) {
      if (b.most_m3 < m3) continue;  // every spot of the stretch is worn less
      for (const WearSpot& w : b.spots) {
        if (w.worn_m3 < m3) continue;
        if (fn(w)) return;
      }
    }
  }

 private:
  static std::int64_t key_of(std::int64_t bin) { return bin >> kBlockShift; }  // floor, also below 0
  static void refresh(Block& b);

  std::vector<Block> blocks_;  // sorted by key, one for each key some spot has
  std::size_t size_ = 0;
};

}  // namespace kenka
