// A fixed-size log-linear latency histogram (HdrHistogram-style): values in
// microseconds, 128 linear sub-buckets per power of two, so a reported
// percentile is within 1/128 (< 0.8%) of the true value. Memory is fixed
// (~45 KiB) whatever the number of samples; Merge() adds another one.
#ifndef CDR_CLIENTS_LOAD_HISTOGRAM_H_
#define CDR_CLIENTS_LOAD_HISTOGRAM_H_

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

namespace cdr::load {

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 7;  // 128 sub-buckets per power of two
  static constexpr int kSub = 1 << kSubBits;
  static constexpr int kMaxExp = 42;  // up to 2^42 us (~50 days): never clipped in practice
  static constexpr int kBuckets = (kMaxExp - kSubBits + 2) * kSub;

  // Records one latency of `us` microseconds (negative counts as 0).
  void Record(int64_t us) {
    const uint64_t v = us < 0 ? 0 : static_cast<uint64_t>(us);
    ++counts_[Index(v)];
    ++count_;
    sum_us_ += v;
    max_us_ = std::max(max_us_, v);
  }

  void Merge(const LatencyHistogram& o) {
    for (int i = 0; i < kBuckets; ++i) counts_[i] += o.counts_[i];
    count_ += o.count_;
    sum_us_ += o.sum_us_;
    max_us_ = std::max(max_us_, o.max_us_);
  }

  uint64_t count() const { return count_; }
  uint64_t max_us() const { return max_us_; }
  double mean_us() const { return count_ == 0 ? 0 : static_cast<double>(sum_us_) / count_; }

  // The smallest bucket upper edge below which at least fraction `q` (0..1]
  // of the samples lie, capped at the exact maximum. 0 when empty.
  uint64_t Percentile(double q) const {
    if (count_ == 0) return 0;
    const uint64_t rank =
        std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(q * static_cast<double>(count_))));
    uint64_t seen = 0;
    for (int i = 0; i < kBuckets; ++i) {
      seen += counts_[i];
      if (seen >= rank) return std::min(UpperEdge(i), max_us_);
    }
    return max_us_;
  }

 private:
  static int Index(uint64_t v) {
    if (v < static_cast<uint64_t>(kSub)) return static_cast<int>(v);
    const int exp = std::bit_width(v) - 1;  // >= kSubBits
    if (exp > kMaxExp) return kBuckets - 1;
    const int shift = exp - kSubBits;
    const int sub = static_cast<int>((v >> shift) & (kSub - 1));  // top bit dropped
    return (shift + 1) * kSub + sub;
  }
  // The largest value that maps to bucket i.
  static uint64_t UpperEdge(int i) {
    if (i < kSub) return static_cast<uint64_t>(i);
    const int shift = i / kSub - 1;
    const uint64_t sub = static_cast<uint64_t>(i % kSub);
    const uint64_t lo = (static_cast<uint64_t>(kSub) + sub) << shift;
    return lo + ((uint64_t{1} << shift) - 1);
  }

  std::array<uint64_t, kBuckets> counts_{};
  uint64_t count_ = 0;
  uint64_t sum_us_ = 0;
  uint64_t max_us_ = 0;
};

}  // namespace cdr::load

#endif  // CDR_CLIENTS_LOAD_HISTOGRAM_H_
