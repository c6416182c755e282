// A growable array whose elements never move: storage in fixed-size chunks,
// so growth neither copies elements nor invalidates references. Freed chunks
// go to a small per-thread pool (at most kPooledChunks per element type) and
// are reused by the next vector on that thread, so a worker that runs search
// after search does not page-fault fresh memory for every one.
#ifndef CDR_CORE_COMMON_CHUNKED_VECTOR_H_
#define CDR_CORE_COMMON_CHUNKED_VECTOR_H_

#include <cstddef>
#include <memory>
#include <vector>

namespace cdr {

template <typename T, int kChunkBytes = 96 * 1024>
class ChunkedVector {
 public:
  static constexpr std::size_t kPerChunk = kChunkBytes / sizeof(T) > 0 ? kChunkBytes / sizeof(T) : 1;
  static constexpr std::size_t kPooledChunks = 32;

  ChunkedVector() = default;
  ChunkedVector(const ChunkedVector&) = delete;
  ChunkedVector& operator=(const ChunkedVector&) = delete;
  ~ChunkedVector() {
    std::vector<std::unique_ptr<T[]>>& pool = Pool();
    for (auto& chunk : chunks_) {
      if (pool.size() >= kPooledChunks) break;
      pool.push_back(std::move(chunk));
    }
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  // Appends `value`; returns its index.
  std::size_t push_back(const T& value) {
    if (size_ == chunks_.size() * kPerChunk) {
      std::vector<std::unique_ptr<T[]>>& pool = Pool();
      if (!pool.empty()) {
        chunks_.push_back(std::move(pool.back()));
        pool.pop_back();
      } else {
        chunks_.push_back(std::make_unique_for_overwrite<T[]>(kPerChunk));
      }
    }
    (*this)[size_] = value;
    return size_++;
  }

  // Drops the last element (its storage is kept for the next push_back).
  void pop_back() { --size_; }

  T& operator[](std::size_t i) { return chunks_[i / kPerChunk][i % kPerChunk]; }
  const T& operator[](std::size_t i) const { return chunks_[i / kPerChunk][i % kPerChunk]; }

 private:
  static std::vector<std::unique_ptr<T[]>>& Pool() {
    thread_local std::vector<std::unique_ptr<T[]>> pool;
    return pool;
  }
  std::vector<std::unique_ptr<T[]>> chunks_;
  std::size_t size_ = 0;
};

}  // namespace cdr

#endif  // CDR_CORE_COMMON_CHUNKED_VECTOR_H_
