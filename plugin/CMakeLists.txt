# ParaView plugin HexMatch (HexMatch.so): Filters > Hex Mesh > Match Interface, Hex Sheets,
# Interface Chords, and the "Hex Mesh" toolbar. Built against the same VTK as hexdual::io
# (ParaView's own), so ParaView never loads a second VTK.
set(HEXDUAL_PLUGIN_WARNINGS -Wall -Wextra -Wshadow -Wnon-virtual-dtor)
if(HEXDUAL_WERROR)
  list(APPEND HEXDUAL_PLUGIN_WARNINGS -Werror)
endif()

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/HexMatch/paraview.plugin"
  PROVIDES_PLUGINS hexmatch_plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)

set(HEXMATCH_PLUGIN_SUBDIR
    "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins")
paraview_plugin_build(
  PLUGINS ${hexmatch_plugins}
  TARGET hexmatch_paraview_plugins
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${HEXMATCH_PLUGIN_SUBDIR}"
  PLUGINS_FILE_NAME "hexmatch.plugins.xml"
  INSTALL_HEADERS OFF)

# Where the build puts HexMatch.so (tests load it from here).
set(HEXMATCH_PLUGIN_FILE
    "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${HEXMATCH_PLUGIN_SUBDIR}/HexMatch/HexMatch.so"
    CACHE INTERNAL "The built ParaView plugin")
