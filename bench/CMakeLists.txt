find_package(benchmark REQUIRED)

# Kernel: topology, dual, quality on a structured 100^3 grid, with VTK's vtkMeshQuality beside
# ours; I/O: our .vtu read/write beside VTK's own reader and writer on the same file.
add_executable(bench_kernel bench_kernel.cpp)
target_link_libraries(bench_kernel PRIVATE hexdual::core benchmark::benchmark hexdual_warnings
                      VTK::CommonDataModel VTK::FiltersVerdict)
add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE hexdual::io benchmark::benchmark hexdual_warnings
                      VTK::CommonDataModel VTK::IOXML)
add_executable(bench_ops bench_ops.cpp)
target_link_libraries(bench_ops PRIVATE hexdual::core benchmark::benchmark hexdual_warnings)
add_executable(bench_match bench_match.cpp)
target_link_libraries(bench_match PRIVATE hexdual::io benchmark::benchmark hexdual_warnings)
