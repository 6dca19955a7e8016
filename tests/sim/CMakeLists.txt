trav_add_test(trav_sim_tests
  SOURCES
    ScenarioTest.cpp
    WorldTest.cpp
    RaycastTest.cpp
    SensorsTest.cpp
    VehicleTest.cpp
    NotEasyTest.cpp
    SimulationTest.cpp
  LIBS trav::sim trav::io opencv_imgproc)
