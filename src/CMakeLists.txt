# The rooms, in the order they depend on each other (docs/architecture.md). Libraries that wrap a
# heavy dependency (assimp, PCL, CGAL, Ipopt, urdfdom) are named after it and hold only that glue.
set(REULEAUX_INCLUDE ${PROJECT_SOURCE_DIR}/include)

# lie: header-only, Eigen only.
add_library(reuleaux_lie INTERFACE)
target_include_directories(reuleaux_lie INTERFACE $<BUILD_INTERFACE:${REULEAUX_INCLUDE}> $<INSTALL_INTERFACE:include>)
target_link_libraries(reuleaux_lie INTERFACE Eigen3::Eigen)

add_subdirectory(geometry)
add_subdirectory(io/formats)
if(REULEAUX_FUZZ)
  return()  # the fuzz targets need only the readers and the mesh repairs
endif()
find_package(OpenMP)
# OpenCASCADE, for the STEP and IGES reader (io/) and the CAD solids of the tests (shapes/). Its
# CMake package on Debian 12 declares every toolkit as an imported target.
find_package(OpenCASCADE CONFIG REQUIRED)
add_subdirectory(symmetry)
add_subdirectory(segmentation)
add_subdirectory(kinematics)
add_subdirectory(kinematics/parsers)
add_subdirectory(grasp)
add_subdirectory(shapes)

# The engine without any heavy dependency: what `Reuleaux::core` exports.
add_library(reuleaux_core INTERFACE)
target_link_libraries(reuleaux_core INTERFACE reuleaux_lie reuleaux_geometry reuleaux_symmetry reuleaux_segmentation reuleaux_kinematics reuleaux_grasp)

add_subdirectory(util)
add_subdirectory(spatial)
add_subdirectory(io)
add_subdirectory(pipeline)
add_subdirectory(assembly)
add_subdirectory(visibility)
add_subdirectory(report)
add_subdirectory(store)
add_subdirectory(cli)
add_subdirectory(python)
