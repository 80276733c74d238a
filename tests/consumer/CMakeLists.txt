# A separate project built against an installed Reuleaux (tests/consumer/run.sh installs it into
# a temporary prefix and builds this with CMAKE_PREFIX_PATH set to it): the README's library
# snippet, and one program per exported entry point.
cmake_minimum_required(VERSION 3.16)
project(reuleaux_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Reuleaux 0.1 REQUIRED)
add_executable(uses_lie uses_lie.cpp)
target_link_libraries(uses_lie PRIVATE Reuleaux::lie)
add_executable(uses_io uses_io.cpp)
target_link_libraries(uses_io PRIVATE Reuleaux::pipeline)
