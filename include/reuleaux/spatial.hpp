// Umbrella header of the spatial room: the k-d tree, the normals of point clouds, distances to sampled and meshed surfaces, the thread setting.
#pragma once

#include <reuleaux/spatial/cloud_normals.hpp>
#include <reuleaux/spatial/mesh_distance.hpp>
#include <reuleaux/spatial/point_tree.hpp>
#include <reuleaux/spatial/sample_distance.hpp>
#include <reuleaux/spatial/threads.hpp>
