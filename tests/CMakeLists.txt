find_package(GTest REQUIRED)
include(GoogleTest)

# Where the real data of ../shared/data lives; tests that need it skip, saying so, when it is absent.
set(TRAV_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "shared/data folder for tests")

# trav_add_test(NAME [WHOLE] [SECONDS s] SOURCES... LIBS ...): one gtest executable, its tests discovered into
# ctest (WHOLE: one ctest entry that runs every test in one process, for suites whose shared set-up is
# expensive; SECONDS: about how long it runs, so that `ctest -j` starts it (all its tests) first on a fresh
# clone, which has no timing history: started last, the 3.7-minute suite ran alone at the end of CI's Release
# stage).
# TRAV_TEST_PROCESS_PER_EXECUTABLE: every executable is one ctest entry, as WHOLE. Under ASan a process costs
# about half a second before its first test (ASan's start-up and LibTorch's static registration): ~300 processes
# of one short test each were a fifth of the ASan job's test time. Off by default: `ctest -R` selects tests.
option(TRAV_TEST_PROCESS_PER_EXECUTABLE "Register each test executable as one ctest entry (CI's ASan job)" OFF)

function(trav_add_test name)
  cmake_parse_arguments(ARG "WHOLE" "SECONDS" "SOURCES;LIBS" ${ARGN})
  if(TRAV_TEST_PROCESS_PER_EXECUTABLE)
    set(ARG_WHOLE ON)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main trav_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    TRAV_SHARED_DATA_DIR="${TRAV_SHARED_DATA_DIR}"
    TRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(ARG_WHOLE)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 1200)
    if(ARG_SECONDS)
      set_tests_properties(${name} PROPERTIES COST ${ARG_SECONDS})
    endif()
  else()
    set(cost)
    if(ARG_SECONDS)
      set(cost COST ${ARG_SECONDS})
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${cost})
  endif()
endfunction()

# TRAV_TEST_DIRS: the test folders to build; empty (the default) builds every folder of the configured modules.
# CI names its own (scripts/test.sh): the ThreadSanitizer job the threaded suites only (the other learning
# suites run LibTorch's OpenMP threads, which TSan cannot see), the Release job the suites ASan does not run.
set(TRAV_TEST_DIRS "" CACHE STRING "Test folders to build (empty: all that the configured modules have)")
set(trav_test_dirs ${TRAV_TEST_DIRS})
if(NOT trav_test_dirs)
  set(trav_test_dirs core curves io drive eval plugin planners demos cli consumer benchmarks fuzz)
  if(TRAV_BUILD_PERCEPTION)
    list(APPEND trav_test_dirs sim bev labels dataset)
  endif()
  if(TARGET trav_learning)
    list(APPEND trav_test_dirs learning)
  endif()
  if(TARGET trav_online)
    list(APPEND trav_test_dirs online live)
  endif()
endif()
foreach(dir ${trav_test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
