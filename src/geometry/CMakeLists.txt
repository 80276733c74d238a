# Surfaces: sample and mesh types, mesh repair and crease-aware normals. Eigen only.
add_library(reuleaux_geometry STATIC mesh.cpp cloud_statistics.cpp)
target_link_libraries(reuleaux_geometry PUBLIC reuleaux_lie PRIVATE reuleaux_warnings)
