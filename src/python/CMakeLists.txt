# The Python package: build/python/reuleaux/ (the pure-Python __init__.py copied beside the
# compiled _reuleaux module), importable with PYTHONPATH=build/python. Built when pybind11 and a
# Python with its development files are found (scripts/setup.sh installs pybind11-dev, python3-dev
# and python3-numpy).
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python package is not built (bash scripts/setup.sh installs pybind11-dev)")
  return()
endif()
# NO_EXTRAS: no link-time optimisation (minutes on 2 cores for no measurable gain: the work is in
# the static libraries, already optimised).
pybind11_add_module(_reuleaux NO_EXTRAS module.cpp)
target_link_libraries(_reuleaux PRIVATE reuleaux_report reuleaux_report_grasp reuleaux_pipeline reuleaux_assembly reuleaux_visibility reuleaux_parsers
                                        reuleaux_kinematics_ipopt reuleaux_warnings)
target_compile_definitions(_reuleaux PRIVATE REULEAUX_VERSION="${PROJECT_VERSION}")
set(package_dir ${PROJECT_BINARY_DIR}/python/reuleaux)
set_target_properties(_reuleaux PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
# The pure-Python half, its type stubs (PEP 561: py.typed marks the package as typed).
set(package_files __init__.py __init__.pyi py.typed)
foreach(f ${package_files})
  add_custom_command(TARGET _reuleaux POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/python/reuleaux/${f} ${package_dir}/${f})
endforeach()
# `cmake --install build --prefix P` puts the package where that Python looks for a prefix's
# packages: P/lib/python3.X/site-packages/reuleaux (~/.local's is the user's site directory).
set(REULEAUX_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the Python package, relative to the prefix")
# OPTIONAL: a build of the program alone (scripts/run.sh) installs without the module.
install(TARGETS _reuleaux LIBRARY DESTINATION ${REULEAUX_PYTHON_INSTALL_DIR}/reuleaux OPTIONAL)
list(TRANSFORM package_files PREPEND ${PROJECT_SOURCE_DIR}/python/reuleaux/)
install(FILES ${package_files} DESTINATION ${REULEAUX_PYTHON_INSTALL_DIR}/reuleaux)
set(REULEAUX_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
