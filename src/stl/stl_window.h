#pragma once
/// Sliding-window aggregates for the online STL evaluator (stl/stl_online.h), allocation-free
/// after construction. docs/requirements.md §3 gives the algorithms.
///
/// * MonotoneWindow: min or max over a window of the most recent samples, O(1) amortised per
///   sample (a monotone deque over a preallocated ring). Undefined samples (NaN) are absorbing:
///   a window holding one has an undefined aggregate.
/// * TwoStackWindow: any associative (not necessarily commutative) aggregate over a FIFO window,
///   O(1) amortised per sample: a front part holding suffix aggregates and a back part holding
///   one running aggregate; when the front empties, the back is turned into suffix aggregates.
///   The until and since operators aggregate (φ, ψ) pairs with it.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace gaitproof::stl {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// min and max with an absorbing undefined value: NaN if either argument is NaN.
inline double Min(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  return b < a ? b : a;
}
inline double Max(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  return b > a ? b : a;
}

/// A fixed-capacity FIFO ring of T, indexed by the absolute sample index of each element.
template <class T>
class IndexedRing {
 public:
  /// Capacity 0: a ring that is never pushed to (no storage).
  explicit IndexedRing(std::size_t capacity = 1)
      : data_(RoundUp(capacity)), cap_(capacity), mask_(data_.empty() ? 0 : data_.size() - 1) {}
  void Clear() { head_ = size_ = 0; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return cap_; }
  T& front() { return data_[head_]; }
  const T& front() const { return data_[head_]; }
  T& back() { return data_[Wrap(head_ + size_ - 1)]; }
  T& at(std::size_t k) { return data_[Wrap(head_ + k)]; }
  /// Precondition: size() < capacity() (the owner sizes the ring for its window).
  void push_back(const T& v) {
    data_[Wrap(head_ + size_)] = v;
    ++size_;
  }
  void pop_front() {
    head_ = Wrap(head_ + 1);
    --size_;
  }
  void pop_back() { --size_; }
  /// push_back(v), then pop_front(), returning the element popped (v itself when empty).
  T PushPop(const T& v) {
    data_[Wrap(head_ + size_)] = v;
    const T r = data_[head_];
    head_ = Wrap(head_ + 1);
    return r;
  }
  /// Drops elements from the back while pred(back()) (the counters kept in registers).
  template <class Pred>
  void pop_back_while(Pred pred) {
    std::size_t n = size_;
    std::size_t i = head_ + n;  // one past the back, below 2·capacity
    const T* d = data_.data();
    while (n > 0) {
      --i;
      if (!pred(d[Wrap(i)])) break;
      --n;
    }
    size_ = n;
  }
  /// Drops elements from the front while pred(front()).
  template <class Pred>
  void pop_front_while(Pred pred) {
    std::size_t n = size_, h = head_;
    const T* d = data_.data();
    while (n > 0 && pred(d[h])) {
      h = Wrap(h + 1);
      --n;
    }
    head_ = h;
    size_ = n;
  }

 private:
  // The storage is a power of two of elements at least the capacity: a mask wraps an index.
  static std::size_t RoundUp(std::size_t n) {
    if (n == 0) return 0;  // a ring its owner never uses: no storage
    std::size_t p = 1;
    while (p < n) p <<= 1;
    return p;
  }
  std::size_t Wrap(std::size_t i) const { return i & mask_; }
  std::vector<T> data_;
  std::size_t cap_;
  std::size_t mask_;
  std::size_t head_{0};
  std::size_t size_{0};
};

/// Min (is_min) or max over the samples pushed with index >= lo, with NaN absorbing.
class MonotoneWindow {
 public:
  /// window 0: a window that is never pushed to (no storage).
  MonotoneWindow(bool is_min = true, std::size_t window = 1) : is_min_(is_min), ring_(window ? window + 1 : 0) {}
  void Reset() {
    ring_.Clear();
    last_nan_ = -1;
  }
  /// Appends sample `index` (indices strictly increasing).
  void Push(std::int64_t index, double v) {
    if (std::isnan(v)) {
      last_nan_ = index;
      return;
    }
    // Samples the new one dominates can never be the aggregate again.
    while (!ring_.empty() && (is_min_ ? ring_.back().v >= v : ring_.back().v <= v)) ring_.pop_back();
    ring_.push_back({index, v});
  }
  /// Push for a window known to be a min (kMin) or a max window: the same operations without
  /// the test of is_min.
  template <bool kMin>
  void PushAs(std::int64_t index, double v) {
    if (std::isnan(v)) {
      last_nan_ = index;
      return;
    }
    ring_.pop_back_while([v](const Entry& e) { return kMin ? e.v >= v : e.v <= v; });
    ring_.push_back({index, v});
  }
  /// Drops the samples with index < lo.
  void Expire(std::int64_t lo) {
    while (!ring_.empty() && ring_.front().i < lo) ring_.pop_front();
  }
  /// Expire(lo) then Query(lo), for a window known to be a min (kMin) or a max window.
  template <bool kMin>
  double ExpireQueryAs(std::int64_t lo) {
    ring_.pop_front_while([lo](const Entry& e) { return e.i < lo; });
    if (last_nan_ >= lo) return kNaN;
    if (ring_.empty()) return kMin ? kInf : -kInf;
    return ring_.front().v;
  }
  /// The aggregate over the pushed samples with index >= lo (after Expire(lo)); +inf (min) or
  /// -inf (max) when none was pushed, NaN when one of them was undefined.
  double Query(std::int64_t lo) const {
    if (last_nan_ >= lo) return kNaN;
    if (ring_.empty()) return is_min_ ? kInf : -kInf;
    return ring_.front().v;
  }

 private:
  struct Entry {
    std::int64_t i{0};
    double v{0.0};
  };
  bool is_min_;
  IndexedRing<Entry> ring_;
  std::int64_t last_nan_{-1};
};

/// FIFO window aggregate of an associative operator Op (static Seg Combine(const Seg& earlier,
/// const Seg& later)). Elements carry their sample index; Query needs a non-empty window.
template <class Seg, class Op>
class TwoStackWindow {
 public:
  /// window 0: a window that is never pushed to (no storage).
  explicit TwoStackWindow(std::size_t window = 1)
      : items_(window ? window + 1 : 0), suffix_(window ? window + 1 : 0) {}
  void Reset() {
    items_.Clear();
    suffix_.Clear();
    front_count_ = 0;
    has_back_ = false;
  }
  bool empty() const { return items_.empty(); }
  void Push(std::int64_t index, const Seg& s) {
    items_.push_back({index, s});
    suffix_.push_back(s);
    back_ = has_back_ ? Op::Combine(back_, s) : s;
    has_back_ = true;
  }
  /// Drops the elements with index < lo.
  void Expire(std::int64_t lo) {
    while (!items_.empty() && items_.front().i < lo) {
      if (front_count_ == 0) Flip();
      items_.pop_front();
      suffix_.pop_front();
      --front_count_;
    }
  }
  /// The aggregate of the window, earliest element first. Precondition: !empty().
  Seg Query() {
    if (front_count_ == 0) return back_;
    const Seg& f = suffix_.front();
    return has_back_ ? Op::Combine(f, back_) : f;
  }

 private:
  struct Item {
    std::int64_t i{0};
    Seg s{};
  };
  // Every element becomes part of the front: suffix_[k] = aggregate of elements k..end.
  void Flip() {
    const std::size_t n = items_.size();
    for (std::size_t k = n; k-- > 0;)
      suffix_.at(k) = (k + 1 == n) ? items_.at(k).s : Op::Combine(items_.at(k).s, suffix_.at(k + 1));
    front_count_ = n;
    has_back_ = false;
  }
  IndexedRing<Item> items_;
  IndexedRing<Seg> suffix_;  // suffix aggregates for the front part; raw elements for the back
  std::size_t front_count_{0};
  Seg back_{};
  bool has_back_{false};
};

/// A (φ, ψ) pair or a segment of them, for `φ until ψ`: m = min φ over the segment, u = max over
/// k in the segment of min(ψ(k), min φ over the segment's elements before k).
struct UntilSeg {
  double m{kInf};
  double u{-kInf};
  static UntilSeg Combine(const UntilSeg& a, const UntilSeg& b) { return {Min(a.m, b.m), Max(a.u, Min(a.m, b.u))}; }
};
/// For `φ since ψ`: m = min φ over the segment, u = max over k of min(ψ(k), min φ over the
/// segment's elements after k).
struct SinceSeg {
  double m{kInf};
  double u{-kInf};
  static SinceSeg Combine(const SinceSeg& a, const SinceSeg& b) { return {Min(a.m, b.m), Max(Min(a.u, b.m), b.u)}; }
};

}  // namespace gaitproof::stl
