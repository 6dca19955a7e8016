# trav_make_maps: writes the bundled maps of ../ (see ../README.md). Not installed.
add_executable(trav_make_maps GenerateMaps.cpp)
target_link_libraries(trav_make_maps PRIVATE trav::io trav_warnings)
