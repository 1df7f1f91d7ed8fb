find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per concept; each test case is registered with CTest.
function(hexdual_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main hexdual_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    HEXDUAL_RESOURCES="${PROJECT_SOURCE_DIR}/resources"
    HEXMATCH_EXE="$<TARGET_FILE:hexmatch>")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
endfunction()

hexdual_test(test_hex_tables hexdual::core)
hexdual_test(test_topology hexdual::core)
hexdual_test(test_validate hexdual::core)
hexdual_test(test_classify hexdual::core)
hexdual_test(test_dual hexdual::core)
hexdual_test(test_surface hexdual::core)
hexdual_test(test_quality hexdual::core)
hexdual_test(test_geometry hexdual::core)
hexdual_test(test_quality_vtk hexdual::core VTK::CommonDataModel VTK::FiltersVerdict)
hexdual_test(test_edit hexdual::core)
hexdual_test(test_extract hexdual::core)
hexdual_test(test_dice hexdual::core)
hexdual_test(test_pillow hexdual::core)
hexdual_test(test_collapse hexdual::core)
hexdual_test(test_inflate hexdual::core)
hexdual_test(test_smooth hexdual::core)
hexdual_test(test_ops_examples hexdual::io)
hexdual_test(test_random_ops hexdual::core)
hexdual_test(test_io hexdual::io)
hexdual_test(test_examples hexdual::io)
hexdual_test(test_corrupt_files hexdual::io)
hexdual_test(test_cli hexdual::io nlohmann_json::nlohmann_json)
hexdual_test(test_vtu_compat hexdual::io VTK::CommonDataModel VTK::IOXML)
hexdual_test(test_cli_ops hexdual::io nlohmann_json::nlohmann_json)
add_dependencies(test_cli hexmatch)
add_dependencies(test_cli_ops hexmatch)

# Another project finds the installed package and links hexdual::core (not in the sanitizer
# build, whose libraries need the sanitizer runtime in every program that links them).
if(NOT HEXDUAL_SANITIZE)
add_test(NAME install.consumer_project_links_hexdual_core
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
                 -DMSH_FILE=${PROJECT_SOURCE_DIR}/resources/paved-a.msh
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()
hexdual_test(test_match hexdual::io)
hexdual_test(test_cli_match hexdual::io nlohmann_json::nlohmann_json)
add_dependencies(test_cli_match hexmatch)
hexdual_test(test_cli_hostile hexdual::io)
add_dependencies(test_cli_hostile hexmatch)
hexdual_test(test_atomic_output hexdual::io)
add_dependencies(test_atomic_output hexmatch)
hexdual_test(test_fuzz_regressions hexdual::io)
hexdual_test(test_exodus64 hexdual::io VTK::exodusII ${HEXDUAL_NETCDF_LIBRARY})
hexdual_test(test_quadratic hexdual::io)

# The ParaView plugin (issue #5): pvpython scripts that compare the plugin with the CLI, and the
# GUI under Xvfb. The CLI is the reference, so the tests need it built.
if(HEXDUAL_HAVE_PLUGIN)
  find_program(HEXDUAL_PVPYTHON pvpython REQUIRED)
  find_program(HEXDUAL_PARAVIEW paraview)
  set(_plugin_args ${HEXMATCH_PLUGIN_FILE} $<TARGET_FILE:hexmatch>
                   ${PROJECT_SOURCE_DIR}/resources)
  foreach(script test_match_interface test_dual_filters test_bad_inputs
                 test_quadratic_output)
    add_test(NAME plugin.${script}
             COMMAND ${HEXDUAL_PVPYTHON} --force-offscreen-rendering
                     ${CMAKE_CURRENT_SOURCE_DIR}/plugin/${script}.py ${_plugin_args}
                     ${CMAKE_CURRENT_BINARY_DIR}/plugin-work/${script})
    set_tests_properties(plugin.${script} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}/plugin" TIMEOUT 900)
  endforeach()
  add_test(NAME plugin.installed_plugin_loads_through_PV_PLUGIN_PATH
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin/installed.sh ${PROJECT_BINARY_DIR}
                   ${HEXDUAL_PVPYTHON} $<TARGET_FILE:hexmatch> ${PROJECT_SOURCE_DIR}/resources
                   ${CMAKE_CURRENT_BINARY_DIR}/plugin-work/installed)
  set_tests_properties(plugin.installed_plugin_loads_through_PV_PLUGIN_PATH PROPERTIES
                       TIMEOUT 900)
  find_program(HEXDUAL_PVBATCH pvbatch)
  if(HEXDUAL_PVBATCH)
    add_test(NAME plugin.readme_figures_render
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin/figures.sh ${HEXDUAL_PVBATCH}
                     ${_plugin_args} ${CMAKE_CURRENT_BINARY_DIR}/plugin-work/figures)
    # Without DISPLAY, figures.sh and run_gui.sh each start `xvfb-run -a`, and two of those
    # started together can pick the same display: they take turns.
    set_tests_properties(plugin.readme_figures_render PROPERTIES TIMEOUT 900
                         RESOURCE_LOCK xvfb-run)
  endif()
  if(HEXDUAL_PARAVIEW)
    add_test(NAME plugin.gui_applies_match_interface
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin/run_gui.sh ${HEXDUAL_PARAVIEW}
                     ${HEXDUAL_PVPYTHON} ${_plugin_args}
                     ${CMAKE_CURRENT_BINARY_DIR}/plugin-work/gui)
    set_tests_properties(plugin.gui_applies_match_interface PROPERTIES TIMEOUT 900
                         RESOURCE_LOCK xvfb-run)
  endif()
endif()
