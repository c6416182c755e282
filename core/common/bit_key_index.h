// An index from fixed-size keys of doubles, compared bit for bit, to dense ids
// 0, 1, 2, ... in order of first insertion: the merge of identical mixture
// components (same mean and covariance bits). Open addressing, no allocation
// per key; ids and iteration order depend only on the insertion sequence.
#ifndef CDR_CORE_COMMON_BIT_KEY_INDEX_H_
#define CDR_CORE_COMMON_BIT_KEY_INDEX_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace cdr {

template <std::size_t N>
class BitKeyIndex {
 public:
  using Key = std::array<double, N>;

  // Room for `expected` keys without rehashing.
  explicit BitKeyIndex(std::size_t expected = 16) {
    keys_.reserve(expected);
    hashes_.reserve(expected);
    Rehash(Capacity(expected));
  }

  // The id of `key`, inserting it (with the next id) when new; `inserted`
  // says which.
  std::size_t Insert(const Key& key, bool* inserted) {
    if (2 * (keys_.size() + 1) > slots_.size()) Rehash(2 * slots_.size());
    const uint64_t h = Hash(key);
    for (std::size_t s = h & mask_;; s = (s + 1) & mask_) {
      const int64_t id = slots_[s];
      if (id < 0) {
        slots_[s] = static_cast<int64_t>(keys_.size());
        keys_.push_back(key);
        hashes_.push_back(h);
        *inserted = true;
        return keys_.size() - 1;
      }
      if (hashes_[id] == h && std::memcmp(keys_[id].data(), key.data(), sizeof(Key)) == 0) {
        *inserted = false;
        return static_cast<std::size_t>(id);
      }
    }
  }
  std::size_t size() const { return keys_.size(); }

 private:
  static std::size_t Capacity(std::size_t expected) {
    std::size_t c = 16;
    while (c < 2 * expected) c *= 2;
    return c;
  }
  static uint64_t Hash(const Key& key) {
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (double v : key) {
      uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      h ^= bits + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    return h;
  }
  void Rehash(std::size_t capacity) {
    slots_.assign(capacity, -1);
    mask_ = capacity - 1;
    for (std::size_t id = 0; id < keys_.size(); ++id) {
      std::size_t s = hashes_[id] & mask_;
      while (slots_[s] >= 0) s = (s + 1) & mask_;
      slots_[s] = static_cast<int64_t>(id);
    }
  }
  std::vector<int64_t> slots_;
  std::vector<Key> keys_;
  std::vector<uint64_t> hashes_;
  std::size_t mask_ = 0;
};

}  // namespace cdr

#endif  // CDR_CORE_COMMON_BIT_KEY_INDEX_H_
