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
  trav/EvalCommand.cpp
  trav/CalibrateCommand.cpp
)
target_link_libraries(trav PRIVATE trav_app trav_eval CLI11::CLI11 trav_warnings)
if(TARGET trav_dataset)
  # trav simulate, trav bev: the perception modules (TRAV_BUILD_PERCEPTION).
  target_sources(trav_app PRIVATE app/DatasetPreview.cpp)
  target_link_libraries(trav_app PUBLIC trav_sim trav_dataset)
  target_compile_definitions(trav_app PUBLIC TRAV_HAVE_PERCEPTION)
  target_sources(trav PRIVATE trav/SimulateCommand.cpp trav/BevCommand.cpp)
endif()
if(TARGET trav_online)
  # trav train, trav run: the network (TRAV_BUILD_LEARNING, LibTorch) and the live cost layer.
  target_sources(trav_app PRIVATE app/LiveRun.cpp app/ClosedLoopDrive.cpp app/OfflinePrediction.cpp
    app/Reproduction.cpp app/LocalRanks.cpp app/VehiclePlanning.cpp)
  target_link_libraries(trav_app PUBLIC trav_online trav_learning trav_eval)
  target_compile_definitions(trav_app PUBLIC TRAV_HAVE_LEARNING)
  # trav reproduce's full run trains with configs/cpu.yaml, built in (app/ResultsConfig.h.in): one file holds
  # its values, and an installed trav needs no repository beside it.
  set(TRAV_RESULTS_CONFIG ${PROJECT_SOURCE_DIR}/configs/cpu.yaml)
  file(READ ${TRAV_RESULTS_CONFIG} TRAV_RESULTS_CONFIG_YAML)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TRAV_RESULTS_CONFIG})
  configure_file(app/ResultsConfig.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/ResultsConfig.h @ONLY)
  target_include_directories(trav_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_sources(trav PRIVATE trav/TrainCommand.cpp trav/RunCommand.cpp trav/DriveCommand.cpp
    trav/PredictCommand.cpp trav/ReproduceCommand.cpp)
endif()
if(TARGET trav_online)
  trav_precompile_libtorch(trav_app app/LiveRun.cpp app/ClosedLoopDrive.cpp app/OfflinePrediction.cpp
    app/Reproduction.cpp)
  trav_precompile_libtorch(trav trav/TrainCommand.cpp trav/RunCommand.cpp trav/DriveCommand.cpp)
endif()
install(TARGETS trav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Embedding the plugin in someone else's OMPL code (kept under 40 lines).
add_executable(trav_embed_example examples/embed_plugin.cpp)
target_link_libraries(trav_embed_example PRIVATE trav_plugin trav_planners trav_io)

# Embedding the live cost layer in a vehicle planner: perception thread + replanning thread.
if(TARGET trav_online)
  add_executable(trav_embed_live_example examples/embed_live_layer.cpp)
  target_link_libraries(trav_embed_live_example PRIVATE trav_online trav_drive trav_plugin trav_planners Threads::Threads)
endif()
