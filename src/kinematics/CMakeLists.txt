# Serial chains (Eigen only), and inverse kinematics through Ipopt.
add_library(reuleaux_kinematics STATIC chain.cpp)
target_link_libraries(reuleaux_kinematics PUBLIC reuleaux_lie PRIVATE reuleaux_warnings)

find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(reuleaux_kinematics_ipopt STATIC ik_ipopt.cpp)
target_link_libraries(reuleaux_kinematics_ipopt PUBLIC reuleaux_kinematics PRIVATE PkgConfig::IPOPT reuleaux_warnings)
