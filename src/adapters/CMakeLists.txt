# One small adapter library per heavy dependency; their public headers use Eigen and std only.

# assimp ------------------------------------------------------------------------------------------
find_package(assimp REQUIRED)
add_library(reuleaux_assimp STATIC assimp_mesh.cpp)
target_link_libraries(reuleaux_assimp PUBLIC reuleaux_core PRIVATE assimp::assimp reuleaux_warnings)

# PCL ----------------------------------------------------------------------------------------------
# PCLConfig.cmake on Debian 12 loads VTK, whose MPI targets break the configure step (and it is
# slow); the adapter needs only five PCL libraries, found directly.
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
add_library(reuleaux_pcl STATIC pcl_cloud.cpp)
target_link_libraries(reuleaux_pcl PUBLIC reuleaux_core PRIVATE reuleaux_pcl_deps reuleaux_warnings)
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(reuleaux_pcl PRIVATE OpenMP::OpenMP_CXX)
endif()

# CGAL ---------------------------------------------------------------------------------------------
find_package(CGAL REQUIRED)
add_library(reuleaux_cgal STATIC cgal_distance.cpp cgal_grasp.cpp)
target_link_libraries(reuleaux_cgal PUBLIC reuleaux_core PRIVATE CGAL::CGAL reuleaux_warnings)

# The loading glue over all adapters -------------------------------------------------------------
add_library(reuleaux_io STATIC ../io/part.cpp ../io/sandbox.cpp ../io/write.cpp)
target_link_libraries(reuleaux_io PUBLIC reuleaux_core reuleaux_formats reuleaux_assimp reuleaux_pcl reuleaux_cgal PRIVATE reuleaux_warnings)

# urdfdom ------------------------------------------------------------------------------------------
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(nlohmann_json 3 REQUIRED)
add_library(reuleaux_robot STATIC urdf_chain.cpp ../io/robot.cpp)
target_link_libraries(reuleaux_robot PUBLIC reuleaux_core PRIVATE PkgConfig::URDFDOM nlohmann_json::nlohmann_json reuleaux_warnings)

# Ipopt --------------------------------------------------------------------------------------------
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(reuleaux_ipopt STATIC ipopt_ik.cpp ipopt_grasp.cpp)
target_link_libraries(reuleaux_ipopt PUBLIC reuleaux_core PRIVATE PkgConfig::IPOPT reuleaux_warnings)
