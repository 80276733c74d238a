// PCL's ICP-stability measure behind a header in Eigen types (peer_covariance_pcl.cpp).
#pragma once

#include <reuleaux/geometry/surface.hpp>

#include <vector>

namespace reuleaux::peers {

/// PCL CovarianceSampling::computeConditionNumber on the samples' points and normals (as floats; the
/// area weights are not used, PCL has none): λ_max / λ_min of the 6 × 6 covariance of the wrenches
/// (p × n, n) with points centred and scaled by their mean distance. +∞ when singular.
double pcl_condition_number(const SurfaceSamples& s);

/// Spearman's rank correlation of two equally long series (ties broken by order): how alike two
/// measures rank the same views, 1 for the same order.
double rank_correlation(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace reuleaux::peers
