find_package(Catch2 2.13 REQUIRED)
include(Catch)

# PCL's covariance sampling, the independent registration test (shared with analysis/).
add_library(reuleaux_peer_covariance STATIC ${PROJECT_SOURCE_DIR}/analysis/peers/peer_covariance_pcl.cpp)
target_include_directories(reuleaux_peer_covariance PUBLIC ${PROJECT_SOURCE_DIR}/analysis/peers)
target_link_libraries(reuleaux_peer_covariance PUBLIC reuleaux_core PRIVATE reuleaux_pcl_deps)

# One folder per room of src/, as src/ has them.
add_executable(reuleaux_tests
  main.cpp
  lie/test_lie.cpp
  lie/test_lie_groups.cpp
  geometry/test_cloud_statistics.cpp
  symmetry/test_moment_matrix.cpp
  symmetry/test_symmetry.cpp
  symmetry/test_group.cpp
  symmetry/test_floor.cpp
  symmetry/test_profile.cpp
  symmetry/test_tessellated_screw.cpp
  segmentation/test_patches.cpp
  kinematics/test_kinematics.cpp
  kinematics/test_allocation.cpp
  grasp/test_grasp.cpp
  grasp/test_grasp_request.cpp
  io/test_io.cpp
  io/test_formats.cpp
  io/test_cad.cpp
  spatial/test_neighbourhoods.cpp
  pipeline/test_scans.cpp
  pipeline/test_depth_camera.cpp
  assembly/test_joints.cpp
  visibility/test_visibility.cpp
  report/test_html.cpp
  report/test_schema.cpp
  store/test_store.cpp
  cli/test_cli.cpp
  cli/test_cli_commands.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/huge_pages.cpp  # the program's huge-pages policy, tested as a function
)
find_package(nlohmann_json 3 REQUIRED)
find_package(orocos_kdl REQUIRED)  # the independent implementation the kinematics are checked against
target_include_directories(reuleaux_tests SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(reuleaux_tests PRIVATE reuleaux_pipeline reuleaux_pipeline_grasp reuleaux_assembly reuleaux_visibility reuleaux_report reuleaux_report_grasp reuleaux_shapes reuleaux_shapes_occt reuleaux_parsers reuleaux_kinematics_ipopt reuleaux_grasp_cgal reuleaux_grasp_ipopt reuleaux_store ${orocos_kdl_LIBRARIES} nlohmann_json::nlohmann_json Catch2::Catch2 reuleaux_warnings
                      reuleaux_peer_covariance)
add_dependencies(reuleaux_tests reuleaux)  # the end-to-end tests run the program
target_include_directories(reuleaux_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(reuleaux_tests PRIVATE REULEAUX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  REULEAUX_BINARY_DIR="${PROJECT_BINARY_DIR}")
# --warn NoTests: a CTest entry whose name filter matches nothing fails instead of passing silently
# (a test name with a semicolon, for one, is split in two by CMake).
catch_discover_tests(reuleaux_tests EXTRA_ARGS --warn NoTests)

# The HTML reports in a real browser (tests/browser/check_pages.py), when chromium is installed
# (scripts/setup.sh --test installs it).
find_program(REULEAUX_CHROMIUM NAMES chromium chromium-browser)
find_package(Python3 COMPONENTS Interpreter)
if(REULEAUX_CHROMIUM AND Python3_Interpreter_FOUND)
  add_test(NAME "HTML pages open in headless chromium with no error and show the JSON numbers"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/check_pages.py $<TARGET_FILE:reuleaux> ${REULEAUX_CHROMIUM}
                   ${PROJECT_SOURCE_DIR}/meshes)
  set_tests_properties("HTML pages open in headless chromium with no error and show the JSON numbers" PROPERTIES TIMEOUT 900)
else()
  message(STATUS "chromium not found: the HTML pages are not tested in a browser (bash scripts/setup.sh --test installs it)")
endif()

# The Python package (tests/python, pytest), when it was built and pytest and scipy are there
# (scripts/setup.sh --test installs them).
if(TARGET _reuleaux)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, scipy, numpy" RESULT_VARIABLE python_test_modules OUTPUT_QUIET ERROR_QUIET)
  if(python_test_modules EQUAL 0)
    add_test(NAME "Python package against scipy expm and finite differences and the CLI JSON and FK"
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties("Python package against scipy expm and finite differences and the CLI JSON and FK" PROPERTIES
                         ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;REULEAUX_BIN=$<TARGET_FILE:reuleaux>;REULEAUX_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
                         TIMEOUT 900)
  else()
    message(STATUS "pytest or scipy missing for ${Python_EXECUTABLE}: the Python package is not tested (bash scripts/setup.sh --test)")
  endif()
  # `pip wheel .` and a fresh venv, offline (pip, venv, setuptools and wheel from Debian).
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import setuptools, wheel, venv, ensurepip, pip" RESULT_VARIABLE python_wheel_modules OUTPUT_QUIET ERROR_QUIET)
  if(python_wheel_modules EQUAL 0)
    add_test(NAME "Python wheel builds with pip and installs into a fresh venv"
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/wheel.sh ${Python_EXECUTABLE} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties("Python wheel builds with pip and installs into a fresh venv" PROPERTIES TIMEOUT 900)
  else()
    message(STATUS "pip, venv, setuptools or wheel missing for ${Python_EXECUTABLE}: the wheel is not tested (bash scripts/setup.sh --test)")
  endif()
endif()

# The results store under concurrent shards, a SIGKILL and a resume (tests/store), read back by
# Python's sqlite3 and hashlib and by psql; the PostgreSQL half runs when a server is installed.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest" RESULT_VARIABLE store_test_modules OUTPUT_QUIET ERROR_QUIET)
if(store_test_modules EQUAL 0)
  add_test(NAME "results store holds every file once after three shards and a SIGKILL in SQLite and PostgreSQL"
           COMMAND ${Python_EXECUTABLE} -m pytest -q -rs -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/store)
  set_tests_properties("results store holds every file once after three shards and a SIGKILL in SQLite and PostgreSQL" PROPERTIES
                       ENVIRONMENT "REULEAUX_BIN=$<TARGET_FILE:reuleaux>;REULEAUX_SOURCE_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 900)
else()
  message(STATUS "pytest missing for ${Python_EXECUTABLE}: the results store's batch tests are not run (bash scripts/setup.sh --test)")
endif()

# The installed package, used by a separate project (tests/consumer): cmake --install into a
# temporary prefix, find_package(Reuleaux), pkg-config.
add_test(NAME "installed package builds a separate project with find_package and pkg-config"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${Python_EXECUTABLE})
set_tests_properties("installed package builds a separate project with find_package and pkg-config" PROPERTIES TIMEOUT 900)

# The code keeps the house style of the root .clang-format (clang-format -i on a file fixes it).
find_program(REULEAUX_CLANG_FORMAT NAMES clang-format clang-format-14)
if(REULEAUX_CLANG_FORMAT)
  file(GLOB_RECURSE formatted_sources CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.hpp ${PROJECT_SOURCE_DIR}/include/*.hpp
       ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/examples/*.cpp
       ${PROJECT_SOURCE_DIR}/analysis/*.cpp ${PROJECT_SOURCE_DIR}/analysis/*.hpp)
  list(FILTER formatted_sources EXCLUDE REGEX "/tests/data/|/third_party/|/three/")
  add_test(NAME "the code is formatted to the root .clang-format"
           COMMAND ${REULEAUX_CLANG_FORMAT} --dry-run --Werror ${formatted_sources})
else()
  message(STATUS "clang-format not found: the code's formatting is not checked (bash scripts/setup.sh --test installs it)")
endif()
