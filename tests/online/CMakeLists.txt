# trav::online tests: the CRP prototype rules, fixed mode, similarity, bank files; BEV -> odom maps.
if(NOT TARGET trav_online)
  return()
endif()
trav_add_test(trav_online_tests
  SOURCES PrototypeBankTest.cpp OdomMapProjectionTest.cpp CostLayerTest.cpp
  LIBS trav::online trav::plugin trav::sim)
