# Analytic test surfaces with known symmetry, for tests, benchmarks and the sample generator;
# outside the engine.
add_library(reuleaux_shapes STATIC shapes.cpp composites.cpp solids.cpp)
target_link_libraries(reuleaux_shapes PUBLIC reuleaux_symmetry PRIVATE reuleaux_warnings)

# B-rep solids written as STEP and IGES with OpenCASCADE's modelling API: the truth of the CAD
# reader's tests and of analysis/evaluate/evaluate_cad.cpp.
add_library(reuleaux_shapes_occt STATIC cad_solids.cpp cad_truth.cpp)
target_include_directories(reuleaux_shapes_occt SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(reuleaux_shapes_occt PUBLIC reuleaux_shapes reuleaux_io PRIVATE TKXDESTEP TKXDEIGES TKSTEP TKIGES TKXSBase TKXCAF TKLCAF TKCAF
                                                                     TKFillet TKOffset TKBool TKBO TKPrim TKShHealing TKTopAlgo TKGeomAlgo TKBRep
                                                                     TKG3d TKG2d TKGeomBase TKMath TKernel reuleaux_warnings)
