# The filters of the HexMatch plugin, as a VTK module (wrapped for ParaView's server manager).
# They link hexdual::core only; hex_grid.cxx converts vtkUnstructuredGrid <-> HexMesh.
vtk_module_add_module(HexMatch::Filters
  CLASSES vtkHexMatchInterface vtkHexSheets vtkHexInterfaceChords
  SOURCES hex_grid.cxx
  PRIVATE_HEADERS hex_grid.h)
vtk_module_link(HexMatch::Filters PRIVATE hexdual::core)
# Our warnings, without -Wpedantic: VTK's own macros (vtkTypeMacro and friends) end in ';'.
vtk_module_compile_options(HexMatch::Filters PRIVATE ${HEXDUAL_PLUGIN_WARNINGS})
paraview_add_server_manager_xmls(XMLS HexMatch.xml)
