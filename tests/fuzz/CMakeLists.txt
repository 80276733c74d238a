# libFuzzer targets, one per format reader (-DREULEAUX_FUZZ=ON with clang; see scripts/fuzz.sh).
foreach(format stl ply off obj pcd text_points)
  add_executable(fuzz_${format} fuzz_reader.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE REULEAUX_FUZZ_READER=read_${format})
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${format} PRIVATE reuleaux_formats reuleaux_geometry)
endforeach()
