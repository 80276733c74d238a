# analysis/: bench/ (speed beside the peers), evaluate/ (accuracy against analytic truth and
# third-party parts; the sample generator), peers/ (the peers' adapters), results/ (report.md and
# its plots and tables, as evaluate/evaluate.sh writes them), fuzz/ (the mutation campaign).
find_package(nlohmann_json 3 REQUIRED)

add_executable(reuleaux_make_samples evaluate/make_samples.cpp)
target_link_libraries(reuleaux_make_samples PRIVATE reuleaux_report reuleaux_shapes reuleaux_shapes_occt nlohmann_json::nlohmann_json reuleaux_warnings)

# Benchmarks: peers are optional so that a missing one never breaks the build.
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_executable(reuleaux_bench_lie bench/bench_lie.cpp)
  target_include_directories(reuleaux_bench_lie SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(reuleaux_bench_lie PRIVATE reuleaux_core ${orocos_kdl_LIBRARIES})
  # Looked for without QUIET when its config is there: DART 6.12's config, asked QUIET, reports
  # itself not found inside this project (its own dependency lookups), though it is installed.
  find_path(REULEAUX_DART_CONFIG_DIR DARTConfig.cmake PATHS /usr/share/dart/cmake /usr/lib/cmake/dart /usr/local/share/dart/cmake)
  if(REULEAUX_DART_CONFIG_DIR)
    find_package(DART CONFIG PATHS ${REULEAUX_DART_CONFIG_DIR})
  endif()
  if(DART_FOUND)
    target_compile_definitions(reuleaux_bench_lie PRIVATE REULEAUX_HAVE_DART)
    target_link_libraries(reuleaux_bench_lie PRIVATE dart)
  endif()
endif()

# PCL headers appear only in benchmark and peer files here, never in the library.
add_executable(reuleaux_bench_engine bench/bench_engine.cpp)
target_link_libraries(reuleaux_bench_engine PRIVATE reuleaux_core reuleaux_shapes reuleaux_pcl_deps)

find_package(assimp REQUIRED)
add_executable(reuleaux_bench_load bench/bench_load.cpp)
target_link_libraries(reuleaux_bench_load PRIVATE reuleaux_pipeline reuleaux_assembly reuleaux_visibility reuleaux_shapes reuleaux_pcl_deps assimp::assimp)
find_package(OpenMP)
if(OpenMP_CXX_FOUND)
  target_link_libraries(reuleaux_bench_load PRIVATE OpenMP::OpenMP_CXX)
endif()

# The evaluation harness with its peers (PCL SAC, CGAL Efficient RANSAC).
find_package(CGAL REQUIRED)
add_library(reuleaux_peers STATIC peers/peers_pcl.cpp peers/peers_cgal.cpp)
target_link_libraries(reuleaux_peers PUBLIC reuleaux_core PRIVATE reuleaux_pcl_deps CGAL::CGAL)
if(NOT TARGET reuleaux_peer_covariance)  # defined by tests/ when the tests are built
  add_library(reuleaux_peer_covariance STATIC peers/peer_covariance_pcl.cpp)
  target_include_directories(reuleaux_peer_covariance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/peers)
  target_link_libraries(reuleaux_peer_covariance PUBLIC reuleaux_core PRIVATE reuleaux_pcl_deps)
endif()
add_executable(reuleaux_evaluate_visibility evaluate/evaluate_visibility.cpp)
target_link_libraries(reuleaux_evaluate_visibility PRIVATE reuleaux_peer_covariance reuleaux_pipeline reuleaux_assembly reuleaux_visibility reuleaux_shapes)
target_compile_definitions(reuleaux_evaluate_visibility PRIVATE REULEAUX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(reuleaux_evaluate_real evaluate/evaluate_real.cpp)
target_link_libraries(reuleaux_evaluate_real PRIVATE reuleaux_pipeline reuleaux_assembly reuleaux_visibility nlohmann_json::nlohmann_json)
target_compile_definitions(reuleaux_evaluate_real PRIVATE REULEAUX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(reuleaux_bench_scan bench/bench_scan.cpp)
target_link_libraries(reuleaux_bench_scan PRIVATE reuleaux_pipeline reuleaux_assembly reuleaux_visibility reuleaux_shapes reuleaux_pcl_deps nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_definitions(reuleaux_bench_scan PRIVATE REULEAUX_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(reuleaux_bench_scan reuleaux)  # it times the program
add_executable(reuleaux_bench_joints bench/bench_joints.cpp)
target_link_libraries(reuleaux_bench_joints PRIVATE reuleaux_pipeline reuleaux_assembly reuleaux_visibility reuleaux_shapes)
add_executable(reuleaux_evaluate_joints evaluate/evaluate_joints.cpp)
target_link_libraries(reuleaux_evaluate_joints PRIVATE reuleaux_pipeline reuleaux_assembly reuleaux_shapes reuleaux_warnings)
add_executable(reuleaux_evaluate_patches evaluate/evaluate_patches.cpp)
target_link_libraries(reuleaux_evaluate_patches PRIVATE reuleaux_peers reuleaux_report reuleaux_pipeline reuleaux_assembly reuleaux_visibility reuleaux_shapes reuleaux_shapes_occt nlohmann_json::nlohmann_json)
target_compile_definitions(reuleaux_evaluate_patches PRIVATE REULEAUX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(reuleaux_evaluate evaluate/evaluate.cpp)
target_link_libraries(reuleaux_evaluate PRIVATE reuleaux_peers reuleaux_pipeline reuleaux_assembly reuleaux_visibility reuleaux_shapes)
if(orocos_kdl_FOUND)
  add_executable(reuleaux_bench_kinematics bench/bench_kinematics.cpp)
  target_include_directories(reuleaux_bench_kinematics SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(reuleaux_bench_kinematics PRIVATE reuleaux_parsers reuleaux_kinematics_ipopt ${orocos_kdl_LIBRARIES})
endif()
add_executable(reuleaux_bench_grasp bench/bench_grasp.cpp)
target_link_libraries(reuleaux_bench_grasp PRIVATE reuleaux_pipeline reuleaux_assembly reuleaux_visibility reuleaux_shapes reuleaux_grasp_cgal reuleaux_grasp_ipopt)
# qhull (GraspIt!'s hull for ε) comes with libpcl-dev; the comparison is skipped without it.
find_library(QHULL_R_LIBRARY NAMES qhull_r)
find_path(QHULL_R_INCLUDE_DIR libqhull_r/qhull_ra.h)
if(QHULL_R_LIBRARY AND QHULL_R_INCLUDE_DIR)
  add_library(reuleaux_peer_qhull STATIC peers/peers_qhull.cpp)
  target_include_directories(reuleaux_peer_qhull SYSTEM PRIVATE ${QHULL_R_INCLUDE_DIR})
  target_link_libraries(reuleaux_peer_qhull PUBLIC reuleaux_core PRIVATE ${QHULL_R_LIBRARY})
  target_link_libraries(reuleaux_bench_grasp PRIVATE reuleaux_peer_qhull)
  target_compile_definitions(reuleaux_bench_grasp PRIVATE REULEAUX_HAVE_QHULL)
endif()

# The results store under concurrent writers, beside JSON lines (issue #22).
add_executable(reuleaux_bench_store bench/bench_store.cpp)
target_link_libraries(reuleaux_bench_store PRIVATE reuleaux_store reuleaux_report reuleaux_pipeline reuleaux_assembly reuleaux_visibility nlohmann_json::nlohmann_json)
target_compile_definitions(reuleaux_bench_store PRIVATE REULEAUX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The symmetry group on BOP's LM-O models and the bundled third-party parts, beside BOP's labels
# and a brute-force search (issue #33).
# STEP against STL, and the reader's time against OpenCASCADE's own (peers/peers_occt.cpp).
find_package(OpenCASCADE CONFIG REQUIRED)
add_library(reuleaux_peers_occt STATIC peers/peers_occt.cpp)
target_include_directories(reuleaux_peers_occt SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(reuleaux_peers_occt PUBLIC reuleaux_geometry PRIVATE TKSTEP TKXSBase TKMesh TKTopAlgo TKBRep TKG3d TKGeomBase TKMath TKernel)
add_executable(reuleaux_evaluate_cad evaluate/evaluate_cad.cpp)
target_link_libraries(reuleaux_evaluate_cad PRIVATE reuleaux_peers_occt reuleaux_pipeline reuleaux_shapes_occt nlohmann_json::nlohmann_json reuleaux_warnings)
target_compile_definitions(reuleaux_evaluate_cad PRIVATE REULEAUX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(reuleaux_evaluate_groups evaluate/evaluate_groups.cpp)
target_link_libraries(reuleaux_evaluate_groups PRIVATE reuleaux_pipeline reuleaux_spatial_cgal reuleaux_shapes nlohmann_json::nlohmann_json reuleaux_warnings)
target_compile_definitions(reuleaux_evaluate_groups PRIVATE REULEAUX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Issue #35's speed goal by stage (surface graph, segmenter, whole-part analysis).
add_executable(reuleaux_bench_patches bench/bench_patches.cpp)
target_link_libraries(reuleaux_bench_patches PRIVATE reuleaux_pipeline)
