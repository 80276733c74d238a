# Reports: the JSON of schema reuleaux/analysis-1 and the readable text, for the program and the
# coming Python module alike.
find_package(nlohmann_json 3 REQUIRED)
add_library(reuleaux_report STATIC format.cpp report.cpp)
target_link_libraries(reuleaux_report PUBLIC reuleaux_io nlohmann_json::nlohmann_json PRIVATE reuleaux_warnings)
