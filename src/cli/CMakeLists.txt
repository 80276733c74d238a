# The program: parses, calls the pipeline and the kinematics and grasp libraries, prints.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
add_executable(reuleaux main.cpp args.cpp progress.cpp batch.cpp huge_pages.cpp workers.cpp kinematics_commands.cpp grasp_command.cpp joints_command.cpp visibility_command.cpp store_commands.cpp symmetries_command.cpp)
target_link_libraries(reuleaux PRIVATE reuleaux_report reuleaux_report_grasp reuleaux_pipeline reuleaux_shapes reuleaux_parsers reuleaux_kinematics_ipopt reuleaux_store
                      nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads reuleaux_warnings)
target_compile_definitions(reuleaux PRIVATE REULEAUX_VERSION="${PROJECT_VERSION}")
