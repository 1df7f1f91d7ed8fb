# libFuzzer targets (issue #6), built only in the fuzzing configuration (HEXDUAL_FUZZ, clang):
# one per reader, and one for match_interface on generated pairs. tests/fuzz/run.sh runs them.
foreach(ext vtk vtu msh exo)
  add_executable(fuzz_${ext} fuzz_read.cpp)
  target_compile_definitions(fuzz_${ext} PRIVATE HEXDUAL_FUZZ_EXT=".${ext}")
  target_link_libraries(fuzz_${ext} PRIVATE hexdual::io hexdual_warnings)
  target_link_options(fuzz_${ext} PRIVATE -fsanitize=fuzzer)
endforeach()
# The same .vtu reader from seeds in the layouts VTK writes (ASCII, base64, big-endian, ...),
# where fuzz_vtu starts from hexdual's own layout.
add_executable(fuzz_vtu_vtk fuzz_read.cpp)
target_compile_definitions(fuzz_vtu_vtk PRIVATE HEXDUAL_FUZZ_EXT=".vtu")
target_link_libraries(fuzz_vtu_vtk PRIVATE hexdual::io hexdual_warnings)
target_link_options(fuzz_vtu_vtk PRIVATE -fsanitize=fuzzer)
add_executable(fuzz_match fuzz_match.cpp)
target_link_libraries(fuzz_match PRIVATE hexdual::core hexdual_warnings)
target_link_options(fuzz_match PRIVATE -fsanitize=fuzzer)
