# The bad-input catalogue: needs the whole command line (perception and learning).
# Not in the sanitizer builds: ~100 trav processes cost 220-350 s under ASan (second only to trav_cli_tests) and
# passed clean there twice (2026-12-21); the loaders it feeds are fuzzed and unit-tested under ASan+UBSan.
if(NOT TRAV_BUILD_DEMOS OR NOT TARGET trav_online OR NOT TARGET trav_dataset OR TRAV_SANITIZE OR TRAV_TSAN)
  return()
endif()
trav_add_test(trav_bad_input_catalogue_tests WHOLE SECONDS 120
  SOURCES BadInputCatalogueTest.cpp
  LIBS trav::io)
target_compile_definitions(trav_bad_input_catalogue_tests PRIVATE TRAV_CLI="$<TARGET_FILE:trav>")
add_dependencies(trav_bad_input_catalogue_tests trav)

# trav as processes: signals, kill -9, a full disk, `trav train --nproc 2`. Not in the sanitizer builds either (the
# processes are what it checks; ASan+UBSan ran it clean on 2026-12-21; the libraries it drives have their suites
# there); one ctest per test, so they run beside the catalogue.
trav_add_test(trav_process_tests SECONDS 60
  SOURCES ProcessFaultsTest.cpp
  LIBS trav::io)
target_compile_definitions(trav_process_tests PRIVATE TRAV_CLI="$<TARGET_FILE:trav>")
add_dependencies(trav_process_tests trav)
