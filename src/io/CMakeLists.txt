# Reading and writing: one small library per heavy dependency, then the loader over them.

# assimp: the scene formats (glTF, 3MF, COLLADA, …) and the mesh exporter.
find_package(assimp REQUIRED)
add_library(reuleaux_io_assimp STATIC mesh_file_assimp.cpp)
target_link_libraries(reuleaux_io_assimp PUBLIC reuleaux_geometry PRIVATE assimp::assimp reuleaux_warnings)

# PCL: the PCD writer (and, for the peers in analysis/, all of PCL). PCLConfig.cmake on Debian 12 loads VTK,
# whose MPI targets break the configure step (and it is slow); five PCL libraries are found directly.
find_library(LZ4_LIBRARY NAMES lz4)
find_library(FLANN_CPP_LIBRARY NAMES flann_cpp)
find_path(PCL_INCLUDE_DIR pcl/point_types.h PATH_SUFFIXES pcl-1.13 pcl-1.12 pcl-1.11 pcl-1.10 REQUIRED)
set(PCL_LIBS)
foreach(component common io kdtree search features sample_consensus octree filters segmentation)
  find_library(PCL_${component}_LIBRARY NAMES pcl_${component} REQUIRED)
  list(APPEND PCL_LIBS ${PCL_${component}_LIBRARY})
endforeach()
# PCL as one interface target, for the adapter and for the peers in analysis/.
add_library(reuleaux_pcl_deps INTERFACE)
target_include_directories(reuleaux_pcl_deps SYSTEM INTERFACE ${PCL_INCLUDE_DIR})
target_link_libraries(reuleaux_pcl_deps INTERFACE ${PCL_LIBS} ${FLANN_CPP_LIBRARY} ${LZ4_LIBRARY})
add_library(reuleaux_io_pcl STATIC point_cloud_pcl.cpp)
target_link_libraries(reuleaux_io_pcl PUBLIC reuleaux_symmetry PRIVATE reuleaux_pcl_deps reuleaux_warnings)
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(reuleaux_io_pcl PRIVATE OpenMP::OpenMP_CXX)
endif()

# nanoflann (header-only): the k-d tree of nearest-sample queries; the grid of cubes and the normals of clouds on both.
find_package(nanoflann REQUIRED)
add_library(reuleaux_io_kdtree STATIC point_tree_nanoflann.cpp cell_grid.cpp radix_sort.cpp normals.cpp threads.cpp)
target_link_libraries(reuleaux_io_kdtree PUBLIC reuleaux_symmetry PRIVATE nanoflann::nanoflann reuleaux_warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(reuleaux_io_kdtree PRIVATE OpenMP::OpenMP_CXX)
endif()

# CGAL: the AABB-tree distance to a mesh for the finite-motion check.
find_package(CGAL REQUIRED)
add_library(reuleaux_io_cgal STATIC mesh_distance_cgal.cpp contact_cgal.cpp visibility_cgal.cpp)
target_link_libraries(reuleaux_io_cgal PUBLIC reuleaux_symmetry PRIVATE CGAL::CGAL reuleaux_warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(reuleaux_io_cgal PRIVATE OpenMP::OpenMP_CXX)
endif()

# The loader: files to parts ready for the engine, and the writers.
add_library(reuleaux_io STATIC part.cpp part_patches.cpp joints.cpp pipeline.cpp sandbox.cpp visibility.cpp write.cpp)
target_link_libraries(reuleaux_io PUBLIC reuleaux_core reuleaux_formats reuleaux_io_assimp reuleaux_io_pcl reuleaux_io_kdtree reuleaux_io_cgal
                      PRIVATE reuleaux_warnings)

# urdfdom and JSON chains: robots for the kinematics.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(nlohmann_json 3 REQUIRED)
add_library(reuleaux_robot STATIC robot.cpp robot_urdf.cpp)
target_link_libraries(reuleaux_robot PUBLIC reuleaux_kinematics PRIVATE PkgConfig::URDFDOM nlohmann_json::nlohmann_json reuleaux_warnings)
