add_executable(hexmatch main.cpp cmd_info.cpp cmd_convert.cpp op_common.cpp cmd_extract.cpp
                        cmd_pillow.cpp cmd_dice.cpp cmd_collapse.cpp cmd_inflate.cpp
                        cmd_smooth.cpp cmd_match.cpp read_input.cpp)
target_link_libraries(hexmatch PRIVATE hexdual::io hexdual_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json)
install(TARGETS hexmatch RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
