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
target_link_libraries(_reuleaux PRIVATE reuleaux_report reuleaux_report_grasp reuleaux_pipeline reuleaux_assembly reuleaux_visibility reuleaux_parsers reuleaux_warnings)
set(package_dir ${PROJECT_BINARY_DIR}/python/reuleaux)
set_target_properties(_reuleaux PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
add_custom_command(TARGET _reuleaux POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E copy_if_different ${PROJECT_SOURCE_DIR}/python/reuleaux/__init__.py ${package_dir}/__init__.py)
set(REULEAUX_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
