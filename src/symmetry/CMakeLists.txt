# The symmetry engine: moment matrix, spectrum, classification, decision. Eigen only.
add_library(reuleaux_symmetry STATIC moment_matrix.cpp spectrum.cpp classify.cpp decision.cpp group.cpp profile.cpp tessellated_screw.cpp)
target_link_libraries(reuleaux_symmetry PUBLIC reuleaux_geometry PRIVATE reuleaux_warnings)
