# hexmatch: hexahedral mesh matching (Staten, Shepherd, Shimada) on top of libhexdual.
cmake_minimum_required(VERSION 3.25)
project(hexdual VERSION 0.1.0 DESCRIPTION "Hexahedral mesh dual operators and mesh matching"
        LANGUAGES C CXX)

include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Shared libraries: the ParaView plugin must come out as a loadable .so, and one copy of
# libhexdual then serves the CLI, the plugin and users' programs.
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(HEXDUAL_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(HEXDUAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HEXDUAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HEXDUAL_BUILD_BENCH "Build the Google Benchmark programs" ON)
# libFuzzer targets (clang only): the libraries are instrumented for coverage, with ASan+UBSan.
option(HEXDUAL_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
# The ParaView plugin, when the ParaView SDK is found (never in sanitizer or fuzzing builds: an
# instrumented plugin cannot be loaded into Debian's ParaView).
option(HEXDUAL_BUILD_PLUGIN "Build the ParaView plugin HexMatch when the ParaView SDK is found" ON)

set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Warnings for our own targets only (never for third-party headers, which are SYSTEM).
add_library(hexdual_warnings INTERFACE)
target_compile_options(hexdual_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual)
if(HEXDUAL_WERROR)
  target_compile_options(hexdual_warnings INTERFACE -Werror)
endif()
if(HEXDUAL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HEXDUAL_FUZZ needs clang: configure with CXX=clang++ CC=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HEXDUAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- dependencies --------------------------------------------------------------------------
find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL 5 REQUIRED)

# The ParaView SDK first: it brings its own VTK (with every dependency it needs), which is then
# the VTK that hexdual::io uses too.
set(HEXDUAL_HAVE_PLUGIN OFF)
if(HEXDUAL_BUILD_PLUGIN AND NOT HEXDUAL_SANITIZE AND NOT HEXDUAL_FUZZ)
  # VTK's imported target VTK::libxml2 names LibXml2::LibXml2 without finding it first.
  find_package(LibXml2 QUIET)
  find_package(ParaView QUIET COMPONENTS RemotingServerManager RemotingCore
               OPTIONAL_COMPONENTS pqApplicationComponents pqCore)
  if(ParaView_FOUND)
    message(STATUS "hexdual: ParaView ${ParaView_VERSION} found: building the HexMatch plugin")
    set(HEXDUAL_HAVE_PLUGIN ON)
  else()
    message(STATUS "hexdual: no ParaView SDK (paraview-dev): the HexMatch plugin is not built")
  endif()
endif()

# VTK: ParaView's bundled VTK when the ParaView SDK is installed (Debian cannot install a second
# VTK next to it, and ParaView must never load two), else a standalone VTK 9.
if(NOT VTK_DIR)
  file(GLOB _pv_vtk_dirs LIST_DIRECTORIES true
       "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-*/vtk"
       "/usr/local/lib/cmake/paraview-*/vtk")
  if(_pv_vtk_dirs)
    list(GET _pv_vtk_dirs 0 _pv_vtk_dir)
    set(VTK_DIR "${_pv_vtk_dir}" CACHE PATH "VTK (ParaView's bundled VTK)")
  endif()
endif()
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOCore IOXML IOXMLParser
             IOLegacy exodusII FiltersVerdict)
message(STATUS "hexdual: VTK ${VTK_VERSION} from ${VTK_DIR}")

# netCDF itself (under exodusII): the Exodus reader checks some arrays through it first.
find_library(HEXDUAL_NETCDF_LIBRARY netcdf REQUIRED)
find_library(GMSH_LIBRARY NAMES gmsh REQUIRED)
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
add_library(hexdual_gmsh INTERFACE)
target_link_libraries(hexdual_gmsh INTERFACE ${GMSH_LIBRARY})
target_include_directories(hexdual_gmsh SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})

find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(libhexdual)
if(HEXDUAL_HAVE_PLUGIN)
  add_subdirectory(plugin)
endif()

if(HEXDUAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HEXDUAL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HEXDUAL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# --- install and package config --------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT hexdualTargets NAMESPACE hexdual:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexdual)
configure_package_config_file(cmake/hexdualConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hexdualConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexdual)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hexdualConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hexdualConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/hexdualConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hexdual)
