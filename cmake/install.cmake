# `cmake --install build --prefix P`: headers, the static libraries, the program, an exported
# CMake package (find_package(Reuleaux) gives Reuleaux::lie, header-only; Reuleaux::core, the
# engine with Eigen only; Reuleaux::pipeline, loading and the whole pipeline; Reuleaux::parsers,
# Reuleaux::assembly, Reuleaux::visibility, Reuleaux::report) and a pkg-config file for the core
# (reuleaux.pc).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Exported names: Reuleaux::<name>. The libraries behind the pipeline are exported too (a static
# library's dependencies must be), under their room's names.
set(reuleaux_exported
  reuleaux_warnings reuleaux_lie reuleaux_geometry reuleaux_symmetry reuleaux_segmentation reuleaux_kinematics reuleaux_grasp reuleaux_core
  reuleaux_formats reuleaux_io_assimp reuleaux_pcl_deps reuleaux_io_pcl reuleaux_io_occt reuleaux_io
  reuleaux_spatial reuleaux_spatial_cgal reuleaux_pipeline reuleaux_parsers
  reuleaux_assembly_cgal reuleaux_assembly reuleaux_visibility_cgal reuleaux_visibility
  reuleaux_util reuleaux_schema reuleaux_report)
foreach(target IN LISTS reuleaux_exported)
  string(REPLACE "reuleaux_" "" name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
endforeach()
install(TARGETS ${reuleaux_exported} EXPORT ReuleauxTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS reuleaux RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/reuleaux DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ReuleauxTargets NAMESPACE Reuleaux:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Reuleaux)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ReuleauxConfig.cmake.in ${PROJECT_BINARY_DIR}/ReuleauxConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Reuleaux)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ReuleauxConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ReuleauxConfig.cmake ${PROJECT_BINARY_DIR}/ReuleauxConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Reuleaux)

# pkg-config: the Lie core and the engine (Eigen only); the io room's many dependencies are the
# CMake package's business.
set(pc_libs "-lreuleaux_grasp -lreuleaux_kinematics -lreuleaux_segmentation -lreuleaux_symmetry -lreuleaux_geometry")
file(RELATIVE_PATH pc_to_prefix ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(${PROJECT_SOURCE_DIR}/cmake/reuleaux.pc.in ${PROJECT_BINARY_DIR}/reuleaux.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/reuleaux.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
