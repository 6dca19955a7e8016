# trav::plugin — the OMPL-facing cost layer: map snapshots, objective, validity checker, motion validator.
add_library(trav_plugin
  src/CostFunction.cpp
  src/VehicleFootprint.cpp
  src/CostLayer.cpp
  src/PlanningOptions.cpp
  src/PlanningMap.cpp
  src/PlanningContext.cpp
  src/TraversabilityObjective.cpp
  src/TraversabilityValidityChecker.cpp
  src/TraversabilitySetup.cpp
)
add_library(trav::plugin ALIAS trav_plugin)
set_target_properties(trav_plugin PROPERTIES EXPORT_NAME plugin OUTPUT_NAME trav_plugin)
target_include_directories(trav_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trav_plugin PUBLIC trav_core trav_curves trav_ompl Threads::Threads
  PRIVATE $<BUILD_INTERFACE:trav_warnings>)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_plugin PARENT_SCOPE)
