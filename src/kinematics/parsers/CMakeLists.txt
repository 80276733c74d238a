# Robots read and written: the JSON chain (nlohmann-json) and URDF (read through urdfdom in
# robot_urdf.cpp only; written as plain text).
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(nlohmann_json 3 REQUIRED)
add_library(reuleaux_parsers STATIC chain_json.cpp robot.cpp robot_urdf.cpp urdf_write.cpp)
target_link_libraries(reuleaux_parsers PUBLIC reuleaux_kinematics PRIVATE PkgConfig::URDFDOM nlohmann_json::nlohmann_json reuleaux_warnings)
