# The trav command line and the example programs. Depends on everything; nothing depends on it.
find_package(CLI11 REQUIRED)

# Pieces the commands share (planning jobs, pictures, progress bars); not installed.
add_library(trav_app STATIC
  app/CliSupport.cpp
  app/PlanningJob.cpp
  app/MapRendering.cpp
  app/BenchmarkRunner.cpp
)
set_target_properties(trav_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(trav_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(trav_app PUBLIC trav_plugin trav_planners trav_io opencv_core opencv_imgproc opencv_imgcodecs
  nlohmann_json::nlohmann_json PRIVATE trav_warnings)

add_executable(trav
  trav/main.cpp
  trav/PlanningOptionsCli.cpp
  trav/PlanCommand.cpp
  trav/BenchCommand.cpp
  trav/ExportCostmapCommand.cpp
)
target_link_libraries(trav PRIVATE trav_app CLI11::CLI11 trav_warnings)
install(TARGETS trav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Embedding the plugin in someone else's OMPL code (kept under 40 lines).
add_executable(trav_embed_example examples/embed_plugin.cpp)
target_link_libraries(trav_embed_example PRIVATE trav_plugin trav_planners trav_io)
