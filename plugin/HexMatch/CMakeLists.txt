# The HexMatch plugin: the filters (a VTK module, Filters/) and, in the GUI, the "Hex Mesh"
# toolbar.
set(ui_interfaces)
set(ui_sources)
if(PARAVIEW_USE_QT)
  set(CMAKE_AUTOMOC ON)
  paraview_plugin_add_action_group(
    CLASS_NAME pqHexMatchToolbar
    GROUP_NAME "ToolBar/Hex Mesh"
    INTERFACES ui_interfaces
    SOURCES ui_sources)
  list(APPEND ui_sources pqHexMatchToolbar.h pqHexMatchToolbar.cxx)
endif()

paraview_add_plugin(HexMatch
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES HexMatch::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
  UI_INTERFACES ${ui_interfaces}
  SOURCES ${ui_sources})

if(PARAVIEW_USE_QT)
  target_link_libraries(HexMatch PRIVATE ParaView::pqApplicationComponents ParaView::pqCore)
endif()
target_compile_options(HexMatch PRIVATE ${HEXDUAL_PLUGIN_WARNINGS})
