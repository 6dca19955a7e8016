# Third-party packages, all from Debian (scripts/install-deps.sh installs them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
include(TravFindOmpl)
trav_find_ompl()
if(NOT TRAV_OMPL_FOUND)
  message(FATAL_ERROR "trav: ${TRAV_OMPL_MESSAGE}")
endif()
message(STATUS "trav: ${TRAV_OMPL_MESSAGE}")
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# OMPL 1.5.2 ships variables, not a target (1.7 and later: OMPL_LIBRARIES names ompl::ompl): wrap them in one so every target links it the same way.
if(NOT TARGET trav_ompl)
  add_library(trav_ompl INTERFACE)
  target_include_directories(trav_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(trav_ompl INTERFACE ${OMPL_LIBRARIES})
  set_target_properties(trav_ompl PROPERTIES EXPORT_NAME ompl)
endif()

# yaml-cpp 0.7 in Debian 12 exports the target 'yaml-cpp'; newer ones 'yaml-cpp::yaml-cpp'.
if(TARGET yaml-cpp::yaml-cpp)
  set(TRAV_YAML_TARGET yaml-cpp::yaml-cpp)
else()
  set(TRAV_YAML_TARGET yaml-cpp)
endif()

# LibTorch for trav::learning (optional: the module is skipped when it is not found). Found here, at the
# top, so that its imported targets are visible to the tests and demos too.
if(TRAV_BUILD_LEARNING)
  find_package(Torch QUIET)
endif()
