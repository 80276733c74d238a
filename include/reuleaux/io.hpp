// Reading parts and robots, and writing meshes and clouds: the format readers, the loader that
// prepares a part for the engine, and the adapters (assimp, PCL, CGAL, urdfdom) behind Eigen types.
#pragma once

#include <reuleaux/io/errors.hpp>
#include <reuleaux/io/formats.hpp>
#include <reuleaux/io/mesh_distance.hpp>
#include <reuleaux/io/mesh_file.hpp>
#include <reuleaux/io/part.hpp>
#include <reuleaux/io/point_cloud.hpp>
#include <reuleaux/io/robot.hpp>
#include <reuleaux/io/sandbox.hpp>
#include <reuleaux/io/write.hpp>
