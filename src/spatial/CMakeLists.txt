# Spatial search and what is built on it: the k-d tree (nanoflann), the grid of cubes and its radix
# sort, the normals of point clouds, the distance to sampled surfaces, the one thread setting; and
# the distance to a mesh through CGAL's AABB tree, in a library of its own.
find_package(nanoflann REQUIRED)
add_library(reuleaux_spatial STATIC point_tree_nanoflann.cpp cell_grid.cpp radix_sort.cpp cloud_normals.cpp sample_distance.cpp threads.cpp)
target_link_libraries(reuleaux_spatial PUBLIC reuleaux_geometry PRIVATE nanoflann::nanoflann reuleaux_warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(reuleaux_spatial PRIVATE OpenMP::OpenMP_CXX)
endif()

find_package(CGAL REQUIRED)
add_library(reuleaux_spatial_cgal STATIC mesh_distance_cgal.cpp)
target_link_libraries(reuleaux_spatial_cgal PUBLIC reuleaux_geometry PRIVATE CGAL::CGAL reuleaux_warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(reuleaux_spatial_cgal PRIVATE OpenMP::OpenMP_CXX)
endif()
# The AABB tree over a mesh's triangles (triangle_tree_cgal.hpp) is shared by the CGAL adapters of
# assembly/ and visibility/: they add this folder to their private include path.
set(REULEAUX_CGAL_TREE_DIR ${CMAKE_CURRENT_SOURCE_DIR} PARENT_SCOPE)
