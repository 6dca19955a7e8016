# The bad-input catalogue: needs the whole command line (perception and learning).
if(NOT TRAV_BUILD_DEMOS OR NOT TARGET trav_online OR NOT TARGET trav_dataset)
  return()
endif()
trav_add_test(trav_bad_input_catalogue_tests WHOLE SECONDS 120
  SOURCES BadInputCatalogueTest.cpp
  LIBS trav::io)
target_compile_definitions(trav_bad_input_catalogue_tests PRIVATE TRAV_CLI="$<TARGET_FILE:trav>")
add_dependencies(trav_bad_input_catalogue_tests trav)
