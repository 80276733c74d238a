# Reports: the JSON of schema reuleaux/analysis-1 and the readable text, for the program and the
# coming Python module alike; and the HTML pages, with three.js and the viewer embedded.
find_package(nlohmann_json 3 REQUIRED)
set(embedded_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/three/three.min.js
  ${CMAKE_CURRENT_SOURCE_DIR}/three/OrbitControls.js
  ${CMAKE_CURRENT_SOURCE_DIR}/common.js
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer.js
  ${CMAKE_CURRENT_SOURCE_DIR}/joints.js
  ${CMAKE_CURRENT_SOURCE_DIR}/visibility.js
  ${CMAKE_CURRENT_SOURCE_DIR}/index.js)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_scripts.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_scripts.cpp -DNAMESPACE=reuleaux::report
          "-DENTRIES=kThreeJs=${CMAKE_CURRENT_SOURCE_DIR}/three/three.min.js|kOrbitControlsJs=${CMAKE_CURRENT_SOURCE_DIR}/three/OrbitControls.js|kCommonJs=${CMAKE_CURRENT_SOURCE_DIR}/common.js|kViewerJs=${CMAKE_CURRENT_SOURCE_DIR}/viewer.js|kJointsJs=${CMAKE_CURRENT_SOURCE_DIR}/joints.js|kVisibilityJs=${CMAKE_CURRENT_SOURCE_DIR}/visibility.js|kIndexJs=${CMAKE_CURRENT_SOURCE_DIR}/index.js"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${embedded_sources} ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding three.js and the viewer"
  VERBATIM)
# The schema's one reader and the file fields of result objects: nlohmann-json and util only, so
# that the store links it without the engine.
add_library(reuleaux_schema STATIC schema.cpp)
target_link_libraries(reuleaux_schema PUBLIC reuleaux_util nlohmann_json::nlohmann_json PRIVATE reuleaux_warnings)

add_library(reuleaux_report STATIC format.cpp report.cpp group_report.cpp html.cpp thumbnail.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_scripts.cpp)
target_link_libraries(reuleaux_report PUBLIC reuleaux_schema reuleaux_pipeline reuleaux_assembly reuleaux_visibility nlohmann_json::nlohmann_json PRIVATE reuleaux_warnings)
# One literal of 850 kB (three.js, concatenated from 16 kB pieces) is beyond what -Wpedantic
# wants compilers to promise, and fine for GCC and Clang.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/embedded_scripts.cpp PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

# The grasp report (JSON and text of pipeline::grasp_part) for the program and the Python package.
add_library(reuleaux_report_grasp STATIC grasp_report.cpp)
target_link_libraries(reuleaux_report_grasp PUBLIC reuleaux_report reuleaux_pipeline_grasp PRIVATE reuleaux_warnings)
