# The live cost layer on its own thread while Hybrid-A* plans on its snapshots. A folder of its own so that
# CI's ThreadSanitizer job builds it without the other learning suites (which run LibTorch's OpenMP threads,
# invisible to TSan).
if(NOT TARGET trav_online OR NOT TARGET trav_sim)
  return()
endif()
trav_add_test(trav_live_layer_concurrency_tests
  SOURCES LiveLayerConcurrencyTest.cpp
  LIBS trav::online trav::plugin trav::planners trav::sim)
