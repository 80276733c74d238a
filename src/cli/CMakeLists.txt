find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# JSON and text formatting shared by the commands and the sample generator.
add_library(reuleaux_format STATIC format.cpp)
target_include_directories(reuleaux_format PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(reuleaux_format PUBLIC reuleaux_core nlohmann_json::nlohmann_json PRIVATE reuleaux_warnings)
add_executable(reuleaux main.cpp report.cpp batch.cpp workers.cpp kinematics_commands.cpp grasp_command.cpp)
target_link_libraries(reuleaux PRIVATE reuleaux_format reuleaux_io reuleaux_robot reuleaux_kinematics_ipopt reuleaux_grasp_cgal reuleaux_grasp_ipopt nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads reuleaux_warnings)
target_compile_definitions(reuleaux PRIVATE REULEAUX_VERSION="${PROJECT_VERSION}")
