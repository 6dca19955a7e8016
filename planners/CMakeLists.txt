# trav::planners — Hybrid-A* as an OMPL planner, and planners by name. Knows only OMPL and trav::curves
# (no trav::core / trav::plugin).
add_library(trav_planners
  src/HybridAStar.cpp
  src/LatticeIndex.cpp
  src/MotionPrimitives.cpp
  src/CurveLengthTable.cpp
  src/ObstacleHeuristic.cpp
  src/PlannerRegistry.cpp
  src/PrimitiveTables.cpp
)
add_library(trav::planners ALIAS trav_planners)
set_target_properties(trav_planners PROPERTIES EXPORT_NAME planners OUTPUT_NAME trav_planners)
target_include_directories(trav_planners PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trav_planners PUBLIC trav_curves trav_ompl PRIVATE $<BUILD_INTERFACE:trav_warnings>)

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_planners PARENT_SCOPE)
