# The strict readers of the simple formats. Eigen only, so that the fuzz build needs nothing else.
add_library(reuleaux_formats STATIC file_types.cpp stl.cpp ply.cpp off.cpp obj.cpp pcd.cpp text.cpp)
target_link_libraries(reuleaux_formats PUBLIC reuleaux_lie PRIVATE reuleaux_warnings)
