# libFuzzer harnesses, one per loader (TRAV_BUILD_FUZZERS=ON, clang only: -fsanitize=fuzzer,address,undefined).
# Built by scripts/fuzz.sh, which also runs them on the seed corpora in tests/fuzz/corpus/<harness>/.
if(NOT TRAV_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TRAV_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

function(trav_add_fuzzer name source)
  cmake_parse_arguments(ARG "" "" "LIBS;DEFINITIONS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
endfunction()

# One harness per file of a folder format: `source` writes the file TRAV_FUZZ_<KIND>_FILE names from the input
# and valid companions for the rest. Each entry of FILES is short_name:path_in_the_folder.
function(trav_add_folder_fuzzers source kind)
  cmake_parse_arguments(ARG "" "" "LIBS;FILES" ${ARGN})
  foreach(file ${ARG_FILES})
    string(REPLACE ":" ";" parts ${file})
    list(GET parts 0 short)
    list(GET parts 1 path)
    trav_add_fuzzer(trav_fuzz_${short} ${source} LIBS ${ARG_LIBS} DEFINITIONS TRAV_FUZZ_${kind}_FILE="${path}")
  endforeach()
endfunction()

trav_add_fuzzer(trav_fuzz_map_yaml FuzzMapYaml.cpp LIBS trav::io)
trav_add_fuzzer(trav_fuzz_map_image FuzzMapImage.cpp LIBS trav::io)
trav_add_fuzzer(trav_fuzz_movingai_map FuzzMovingAiMap.cpp LIBS trav::io)
trav_add_fuzzer(trav_fuzz_movingai_scen FuzzMovingAiScen.cpp LIBS trav::io)
if(TARGET trav_eval)
  trav_add_fuzzer(trav_fuzz_calibration_json FuzzCalibration.cpp LIBS trav::eval)
endif()
if(TARGET trav_drive)
  trav_add_folder_fuzzers(FuzzDriveFile.cpp DRIVE LIBS trav_drive opencv_imgcodecs FILES drive_yaml:drive.yaml frames_csv:frames.csv
    poses_csv:poses.csv pcd:lidar/000000.pcd kitti_bin:lidar/000000.bin gt_points:gt_points/000000.label
    gt_png:gt/000000.png)
endif()

# The learning and online loaders. The fuzz build leaves trav::learning out (TRAV_BUILD_LEARNING=OFF: the trainer
# and the network would take minutes to build with clang for no loader code), so their loaders' own units are
# compiled here into one library against LibTorch.
if(NOT TARGET torch)
  find_package(Torch QUIET)
endif()
if(TARGET torch)
  set(src ${PROJECT_SOURCE_DIR}/src)
  add_library(trav_fuzz_loader_units STATIC
    ${src}/learning/NetworkConfig.cpp ${src}/learning/TrainingConfig.cpp ${src}/learning/ModelConfigFile.cpp
    ${src}/learning/BevDataset.cpp
    ${src}/online/PrototypeBank.cpp ${src}/online/SimilarityKernel.cpp ${src}/online/SimilarityMapping.cpp)
  target_include_directories(trav_fuzz_loader_units PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(trav_fuzz_loader_units PUBLIC torch trav_core trav_io opencv_core opencv_imgcodecs
    ${TRAV_YAML_TARGET} nlohmann_json::nlohmann_json)
  trav_add_fuzzer(trav_fuzz_training_config FuzzTrainingConfig.cpp LIBS trav_fuzz_loader_units)
  trav_add_fuzzer(trav_fuzz_model_yaml FuzzModelYaml.cpp LIBS trav_fuzz_loader_units)
  trav_add_fuzzer(trav_fuzz_prototypes_json FuzzPrototypesJson.cpp LIBS trav_fuzz_loader_units)
  trav_add_fuzzer(trav_fuzz_similarity_mapping FuzzSimilarityMapping.cpp LIBS trav_fuzz_loader_units)
  trav_add_folder_fuzzers(FuzzBevDataset.cpp BEV LIBS trav_fuzz_loader_units opencv_imgcodecs FILES
    bev_index:index.csv bev_rgb:bev_rgb/000000.png bev_geom:bev_geom/000000.png bev_labels:labels/000000.png)
else()
  message(STATUS "fuzz: LibTorch not found, the learning and online loaders' harnesses are not built")
endif()
