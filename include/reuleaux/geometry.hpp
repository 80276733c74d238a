// Surfaces as the engine takes them: weighted samples with normals and triangle meshes, and the
// mesh clean-up, repair and crease-aware normals that every loaded mesh gets.
#pragma once

#include <reuleaux/geometry/cloud_statistics.hpp>
#include <reuleaux/geometry/mesh.hpp>
#include <reuleaux/geometry/surface.hpp>
