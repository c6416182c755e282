#include "core/common/chunked_vector.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace cdr {
namespace {

TEST(ChunkedVector, KeepsValuesAndAddressesAcrossGrowth) {
  ChunkedVector<int64_t> v;
  std::vector<const int64_t*> addresses;
  const std::size_t n = 5 * ChunkedVector<int64_t>::kPerChunk + 7;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(v.push_back(static_cast<int64_t>(i * i)), i);
    addresses.push_back(&v[i]);
  }
  ASSERT_EQ(v.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(v[i], static_cast<int64_t>(i * i));
    EXPECT_EQ(&v[i], addresses[i]) << "element " << i << " moved";
  }
}

TEST(ChunkedVector, ReusesPooledChunksWithFreshValues) {
  const std::size_t n = 3 * ChunkedVector<int64_t>::kPerChunk;
  std::vector<const int64_t*> first_chunks;
  {
    ChunkedVector<int64_t> v;
    for (std::size_t i = 0; i < n; ++i) v.push_back(-1);
    for (std::size_t c = 0; c < 3; ++c) first_chunks.push_back(&v[c * ChunkedVector<int64_t>::kPerChunk]);
  }
  ChunkedVector<int64_t> w;  // same thread: takes the pooled chunks
  for (std::size_t i = 0; i < n; ++i) w.push_back(static_cast<int64_t>(i));
  int reused = 0;
  for (std::size_t c = 0; c < 3; ++c)
    for (const int64_t* p : first_chunks) reused += (&w[c * ChunkedVector<int64_t>::kPerChunk] == p);
  EXPECT_EQ(reused, 3);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(w[i], static_cast<int64_t>(i));
}

}  // namespace
}  // namespace cdr
