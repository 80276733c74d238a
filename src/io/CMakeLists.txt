# Files in and out: the strict readers (formats/, Eigen only), assimp for scene formats in a
# child process, the writers, and PCL's PCD writer.

# assimp: the scene formats (glTF, 3MF, COLLADA, …) and the mesh exporter.
find_package(assimp REQUIRED)
add_library(reuleaux_io_assimp STATIC mesh_file_assimp.cpp)
target_link_libraries(reuleaux_io_assimp PUBLIC reuleaux_geometry PRIVATE assimp::assimp reuleaux_warnings)

# PCL: the PCD writer (and, for the peers in analysis/, all of PCL). PCLConfig.cmake on Debian 12 loads VTK,
# whose MPI targets break the configure step (and it is slow); the PCL libraries are found directly.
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
add_library(reuleaux_io_pcl STATIC write_pcd_pcl.cpp)
target_link_libraries(reuleaux_io_pcl PUBLIC reuleaux_geometry PRIVATE reuleaux_pcl_deps reuleaux_warnings)

# OpenCASCADE (found in src/CMakeLists.txt): STEP and IGES (exact faces, tessellation, product
# structure); the adapter links the few toolkits it uses.
add_library(reuleaux_io_occt STATIC cad_occt.cpp cad_names.cpp)
target_include_directories(reuleaux_io_occt SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(reuleaux_io_occt PUBLIC reuleaux_geometry reuleaux_formats PRIVATE TKXDESTEP TKXDEIGES TKSTEP TKIGES TKXSBase TKXCAF TKLCAF TKCAF
                                                                      TKMesh TKTopAlgo TKGeomAlgo TKBRep TKG3d TKG2d TKGeomBase TKMath TKernel reuleaux_warnings)

add_library(reuleaux_io STATIC sandbox.cpp write.cpp cad.cpp)
target_link_libraries(reuleaux_io PUBLIC reuleaux_geometry reuleaux_formats reuleaux_io_assimp reuleaux_io_pcl reuleaux_io_occt PRIVATE reuleaux_warnings)
