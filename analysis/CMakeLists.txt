find_package(nlohmann_json 3 REQUIRED)

add_executable(reuleaux_make_samples make_samples.cpp)
target_link_libraries(reuleaux_make_samples PRIVATE reuleaux_io nlohmann_json::nlohmann_json reuleaux_warnings)

# Benchmarks: peers are optional so that a missing one never breaks the build.
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_executable(reuleaux_bench_lie bench_lie.cpp)
  target_include_directories(reuleaux_bench_lie SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(reuleaux_bench_lie PRIVATE reuleaux_core ${orocos_kdl_LIBRARIES})
  find_package(DART QUIET CONFIG)
  if(DART_FOUND)
    target_compile_definitions(reuleaux_bench_lie PRIVATE REULEAUX_HAVE_DART)
    target_link_libraries(reuleaux_bench_lie PRIVATE dart)
  endif()
endif()

# PCL headers appear only in benchmark and peer files here, never in the library.
add_executable(reuleaux_bench_engine bench_engine.cpp)
target_link_libraries(reuleaux_bench_engine PRIVATE reuleaux_core reuleaux_pcl_deps)

find_package(assimp REQUIRED)
add_executable(reuleaux_bench_load bench_load.cpp)
target_link_libraries(reuleaux_bench_load PRIVATE reuleaux_io reuleaux_pcl_deps assimp::assimp)
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(reuleaux_bench_load PRIVATE OpenMP::OpenMP_CXX)
endif()

# The evaluation harness with its peers (PCL SAC, CGAL Efficient RANSAC).
find_package(CGAL REQUIRED)
add_library(reuleaux_peers STATIC peers_pcl.cpp peers_cgal.cpp)
target_link_libraries(reuleaux_peers PUBLIC reuleaux_core PRIVATE reuleaux_pcl_deps CGAL::CGAL)
add_executable(reuleaux_evaluate evaluate.cpp)
target_link_libraries(reuleaux_evaluate PRIVATE reuleaux_peers reuleaux_io)
if(orocos_kdl_FOUND)
  add_executable(reuleaux_bench_kinematics bench_kinematics.cpp)
  target_include_directories(reuleaux_bench_kinematics SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(reuleaux_bench_kinematics PRIVATE reuleaux_robot reuleaux_ipopt ${orocos_kdl_LIBRARIES})
endif()
add_executable(reuleaux_bench_grasp bench_grasp.cpp)
target_link_libraries(reuleaux_bench_grasp PRIVATE reuleaux_io)
