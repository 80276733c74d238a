# Bytes and text (UTF-8, percent-encoding). Standard library only.
add_library(reuleaux_util STATIC text.cpp)
target_include_directories(reuleaux_util PUBLIC $<BUILD_INTERFACE:${REULEAUX_INCLUDE}> $<INSTALL_INTERFACE:include>)
target_link_libraries(reuleaux_util PRIVATE reuleaux_warnings)
