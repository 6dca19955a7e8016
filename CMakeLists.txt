cmake_minimum_required(VERSION 3.16)
# C is needed too: PCL's config pulls VTK, whose MPI lookup needs a C compiler.
project(trav VERSION 0.1.0 DESCRIPTION "Self-supervised traversability and OMPL planning on it" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(TRAV_BUILD_TESTS "Build the tests" ON)
option(TRAV_BUILD_DEMOS "Build the trav command line and the examples" ON)
option(TRAV_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(TRAV_INSTALL_TEST "Test the installed package with a consumer project" ON)
option(TRAV_SANITIZE "Build with ASan + UBSan" OFF)
option(TRAV_TSAN "Build with ThreadSanitizer" OFF)

include(GNUInstallDirs)
# Installed programs and libraries find trav's shared libraries without LD_LIBRARY_PATH.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TravCompilerFlags)
include(TravDependencies)

add_subdirectory(src)
add_subdirectory(plugin)
add_subdirectory(planners)
if(TRAV_BUILD_DEMOS)
  add_subdirectory(demos)
endif()
if(TRAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(TravPackage)
