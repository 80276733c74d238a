// A stable sort of 64-bit keys for the neighbourhood structures (space-filling-curve order, the
// grid's cubes): a least-significant-digit radix sort, linear in the count, where a comparison
// sort through an index array costs most of a k-d tree's build on 200 000 points.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace reuleaux::spatial {

/// The permutation that sorts `keys` ascending, equal keys in their input order: element j of
/// the result is the index of the j-th smallest key.
std::vector<Eigen::Index> stable_order(const std::vector<std::uint64_t>& keys);

}  // namespace reuleaux::spatial
