# hexdual::core — STL, OpenMesh, Eigen, CGAL (AABB trees, only in geometry.cpp); no VTK, no Qt.
add_library(hexdual_core
  src/buffer.cpp
  src/mesh.cpp
  src/topology.cpp
  src/validate.cpp
  src/classify.cpp
  src/dual.cpp
  src/geometry.cpp
  src/surface.cpp
  src/quality.cpp
  src/summary.cpp
  src/edit.cpp
  src/ops/merge.cpp
  src/ops/duplicate.cpp
  src/ops/extract.cpp
  src/ops/pillow.cpp
  src/ops/dice.cpp
  src/ops/collapse.cpp
  src/ops/inflate.cpp
  src/ops/smooth.cpp
  src/match/interface.cpp
  src/match/region.cpp
  src/match/match.cpp
  src/match/report.cpp)
add_library(hexdual::core ALIAS hexdual_core)
# quality.cpp measures hexes one at a time and two at a time, and the two must agree bit for bit:
# no fused multiply-adds there, whatever the target (-march=native).
set_source_files_properties(src/quality.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
set_target_properties(hexdual_core PROPERTIES OUTPUT_NAME hexdual EXPORT_NAME core
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(hexdual_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hexdual_core PUBLIC OpenMeshCore PRIVATE hexdual_warnings Eigen3::Eigen
                      CGAL::CGAL $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_definitions(hexdual_core PUBLIC _USE_MATH_DEFINES)
target_compile_features(hexdual_core PUBLIC cxx_std_20)
# The sanitizer build is the test suite's debug configuration (assertions on, -g). Its tests ran
# 3.5x longer with everything at -O0 than with the core at -O1 (571 s against 165 s on 2 cores),
# nearly all of that time inside the core; so the core alone is built at -O1, which ASan and
# UBSan support fully. At -O1 with ASan, GCC 12 warns "may be used uninitialized" inside
# OpenMesh's property containers, where nothing is: that warning alone is off, in this build only.
if(HEXDUAL_SANITIZE AND CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_options(hexdual_core PRIVATE -O1
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()

# hexdual::io — .vtu/.vtk (VTK), .msh (read by hexdual, written by the Gmsh API), .exo/.e
# (Exodus II); VTK stays private.
add_library(hexdual_io src/io/io.cpp src/io/vtk_io.cpp src/io/modules.cpp
                       src/io/atomic_file.cpp src/io/vtu_native.cpp src/io/legacy_vtk.cpp
                       src/io/msh_native.cpp)
add_library(hexdual::io ALIAS hexdual_io)
set_target_properties(hexdual_io PROPERTIES OUTPUT_NAME hexdual_io EXPORT_NAME io
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(hexdual_io PUBLIC hexdual_core
  PRIVATE hexdual_warnings VTK::CommonCore VTK::CommonDataModel VTK::IOCore VTK::IOLegacy
          lz4 z lzma)
# The Gmsh API and Exodus II (and the ~130 libraries they load) only when such a file is read
# or written: modules next to libhexdual_io, which loads them (src/io/formats.hpp). Static
# libraries have them built in.
set(hexdual_gmsh_links hexdual_gmsh)
set(hexdual_exodus_links VTK::exodusII ${HEXDUAL_NETCDF_LIBRARY})
if(BUILD_SHARED_LIBS)
  foreach(format gmsh exodus)
    add_library(hexdual_io_${format} MODULE src/io/${format}_io.cpp)
    target_link_libraries(hexdual_io_${format}
                          PRIVATE hexdual_core hexdual_warnings ${hexdual_${format}_links})
    set_target_properties(hexdual_io_${format} PROPERTIES CXX_VISIBILITY_PRESET hidden
                          LIBRARY_OUTPUT_DIRECTORY $<TARGET_FILE_DIR:hexdual_io>)
    add_dependencies(hexdual_io hexdual_io_${format}) # whatever links hexdual_io can use it
    install(TARGETS hexdual_io_${format} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endforeach()
  target_link_libraries(hexdual_io PRIVATE ${CMAKE_DL_LIBS})
else()
  target_sources(hexdual_io PRIVATE src/io/gmsh_io.cpp src/io/exodus_io.cpp)
  target_compile_definitions(hexdual_io PRIVATE HEXDUAL_IO_MODULES_BUILTIN)
  target_link_libraries(hexdual_io PRIVATE ${hexdual_gmsh_links} ${hexdual_exodus_links})
endif()

add_subdirectory(tools/hexmatch)

install(TARGETS hexdual_core hexdual_io EXPORT hexdualTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hexdual DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
