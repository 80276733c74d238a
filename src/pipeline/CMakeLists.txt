# Where the stages meet: a file or an in-memory part loaded and prepared, analysed, segmented
# (run_pipeline and its options), and the grasp stage in a library of its own (Ipopt and CGAL).
add_library(reuleaux_pipeline STATIC part.cpp part_patches.cpp part_group.cpp pipeline.cpp)
target_link_libraries(reuleaux_pipeline PUBLIC reuleaux_core reuleaux_io reuleaux_spatial PRIVATE reuleaux_spatial_cgal reuleaux_warnings)

add_library(reuleaux_pipeline_grasp STATIC grasp_part.cpp)
target_link_libraries(reuleaux_pipeline_grasp PUBLIC reuleaux_pipeline reuleaux_grasp PRIVATE reuleaux_spatial_cgal reuleaux_grasp_cgal reuleaux_grasp_ipopt reuleaux_warnings)
