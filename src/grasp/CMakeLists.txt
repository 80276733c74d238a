# Grasps: quality and synthesis (Eigen only), the exact certificate (CGAL), refinement (Ipopt).
add_library(reuleaux_grasp STATIC grasp.cpp refine.cpp)
target_link_libraries(reuleaux_grasp PUBLIC reuleaux_symmetry PRIVATE reuleaux_warnings)

find_package(CGAL REQUIRED)
add_library(reuleaux_grasp_cgal STATIC certificate_cgal.cpp)
target_link_libraries(reuleaux_grasp_cgal PUBLIC reuleaux_grasp PRIVATE CGAL::CGAL reuleaux_warnings)

find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(reuleaux_grasp_ipopt STATIC refine_ipopt.cpp)
target_link_libraries(reuleaux_grasp_ipopt PUBLIC reuleaux_grasp PRIVATE PkgConfig::IPOPT reuleaux_warnings)
