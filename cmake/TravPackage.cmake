# Installs the libraries, headers and a CMake package so that other projects can
#   find_package(trav REQUIRED)  and link  trav::plugin / trav::planners / trav::io / trav::core.
include(CMakePackageConfigHelpers)
if(TARGET trav_learning)
  set(TRAV_WITH_LEARNING ON)  # travConfig.cmake then finds Torch for trav::learning
else()
  set(TRAV_WITH_LEARNING OFF)
endif()

install(TARGETS ${TRAV_EXPORTED_TARGETS} trav_ompl
  EXPORT travTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(TRAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/trav)
install(EXPORT travTargets NAMESPACE trav:: DESTINATION ${TRAV_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/travConfig.cmake.in
  ${PROJECT_BINARY_DIR}/travConfig.cmake INSTALL_DESTINATION ${TRAV_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/travConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/travConfig.cmake ${PROJECT_BINARY_DIR}/travConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/TravFindOmpl.cmake
  DESTINATION ${TRAV_CMAKE_DIR})
