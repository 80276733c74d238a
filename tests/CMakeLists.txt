find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_executable(reuleaux_tests
  main.cpp
  test_lie.cpp
  test_moment_matrix.cpp
  test_symmetry.cpp
)
target_link_libraries(reuleaux_tests PRIVATE reuleaux_core Catch2::Catch2 reuleaux_warnings)
target_include_directories(reuleaux_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(reuleaux_tests PRIVATE REULEAUX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  REULEAUX_BINARY_DIR="${PROJECT_BINARY_DIR}")
catch_discover_tests(reuleaux_tests)
