// Umbrella header of the geometry room: the engine's two inputs, mesh repair and normals, cloud statistics, surface distance.
#pragma once

#include <reuleaux/geometry/cloud_statistics.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/geometry/surface.hpp>
#include <reuleaux/geometry/surface_distance.hpp>
