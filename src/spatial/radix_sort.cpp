#include "radix_sort.hpp"

#include <algorithm>
#include <numeric>
#include <utility>

namespace reuleaux::spatial {

std::vector<Eigen::Index> stable_order(const std::vector<std::uint64_t>& keys) {
  const std::size_t n = keys.size();
  std::vector<Eigen::Index> order(n), scratch(n);
  std::iota(order.begin(), order.end(), Eigen::Index(0));
  if (n < 2) return order;
  // Four passes of 16 bits, lowest first; each is a stable counting sort of the order so far. A
  // digit that every key shares (the high bits of keys with few bits in use) is skipped.
  constexpr int kBits = 16;
  constexpr std::size_t kBuckets = std::size_t(1) << kBits;
  std::vector<std::size_t> start(kBuckets);
  std::uint64_t differ = 0;  // bits in which some key differs from the first
  for (const std::uint64_t k : keys) differ |= k ^ keys[0];
  for (int shift = 0; shift < 64; shift += kBits) {
    if (((differ >> shift) & (kBuckets - 1)) == 0) continue;
    std::fill(start.begin(), start.end(), 0);
    for (const std::uint64_t k : keys) ++start[(k >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (std::size_t& s : start) sum += std::exchange(s, sum);  // exclusive prefix sums: each digit's first slot
    for (const Eigen::Index i : order) scratch[start[(keys[std::size_t(i)] >> shift) & (kBuckets - 1)]++] = i;
    order.swap(scratch);
  }
  return order;
}

}  // namespace reuleaux::spatial
