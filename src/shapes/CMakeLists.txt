# Analytic test surfaces with known symmetry, for tests, benchmarks and the sample generator;
# outside the engine.
add_library(reuleaux_shapes STATIC shapes.cpp composites.cpp solids.cpp)
target_link_libraries(reuleaux_shapes PUBLIC reuleaux_symmetry PRIVATE reuleaux_warnings)
