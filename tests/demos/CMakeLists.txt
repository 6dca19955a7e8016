if(NOT TRAV_BUILD_DEMOS)
  return()
endif()
# SECONDS: the longest suite of the Release job (CI builds no command line under ASan: scripts/test.sh): started first.
trav_add_test(trav_cli_tests SECONDS 300
  SOURCES CliTest.cpp BenchmarkRunnerTest.cpp
  LIBS trav_app trav::io)
target_compile_definitions(trav_cli_tests PRIVATE TRAV_CLI="$<TARGET_FILE:trav>"
  TRAV_EMBED_EXAMPLE="$<TARGET_FILE:trav_embed_example>")
add_dependencies(trav_cli_tests trav trav_embed_example)
if(TARGET trav_online)
  target_sources(trav_cli_tests PRIVATE ClosedLoopDriveTest.cpp)  # trav drive's follower and collision check
endif()
if(TARGET trav_embed_live_example)
  target_compile_definitions(trav_cli_tests PRIVATE TRAV_EMBED_LIVE_EXAMPLE="$<TARGET_FILE:trav_embed_live_example>")
  add_dependencies(trav_cli_tests trav_embed_live_example)
endif()

# trav reproduce --quick end to end: one process (~1 min in Release; TRAV_SLOW_TESTS, off under ASan).
if(TARGET trav_online AND TRAV_SLOW_TESTS)
  trav_add_test(trav_reproduce_tests WHOLE SECONDS 60 SOURCES ReproduceTest.cpp LIBS trav_app)
endif()
