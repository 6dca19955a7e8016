trav_add_test(trav_io_tests
  SOURCES
    AtomicFileTest.cpp
    StagedFolderTest.cpp
    MapServerIOTest.cpp
    RecordedMapIOTest.cpp
    MovingAiIOTest.cpp
    CostmapExportTest.cpp
    BundledMapsTest.cpp
    InputFilesTest.cpp
  LIBS trav::io opencv_core opencv_imgcodecs ${TRAV_YAML_TARGET})
