// Umbrella header of the segmentation room: patches and features by local slippage.
#pragma once

#include <reuleaux/segmentation/features.hpp>
#include <reuleaux/segmentation/patch.hpp>
#include <reuleaux/segmentation/segment.hpp>
#include <reuleaux/segmentation/surface_fit.hpp>
