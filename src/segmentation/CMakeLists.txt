# Segmentation by local slippage: the segmenter, the surface fit of a patch, features. Eigen only.
add_library(reuleaux_segmentation STATIC segment.cpp surface_fit.cpp features.cpp)
target_link_libraries(reuleaux_segmentation PUBLIC reuleaux_symmetry PRIVATE reuleaux_warnings)
