# trav::learning — section III-C of the method paper: the ResNet encoder-decoder that maps a BEV to
# L2-normalised per-pixel features, the three losses (eq. 5-11), hierarchical K-means prototypes, the BEV
# dataset reader, the trainer and the saved model, and the two baselines of Table I (autoencoder, V-STRONG with
# SLIC region masks). Depends on LibTorch, OpenCV (core, imgproc, imgcodecs, ximgproc: SLIC),
# yaml-cpp (private: config and model files) and the header-only trav/core/Error.h, trav/core/InputLimits.h and
# src/common/YamlFile.h, src/common/YamlFields.h and src/common/AtomicFiles.h — nothing else of trav,
# so that it builds on its own against any LibTorch (Debian's 1.13 CPU, a 2.x CUDA one on a GPU machine):
#   cmake -S src/learning -B build-learning-alone && cmake --build build-learning-alone
cmake_minimum_required(VERSION 3.16)
if(NOT DEFINED PROJECT_NAME)
  project(trav_learning LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(TRAV_LEARNING_STANDALONE ON)
endif()

if(NOT TARGET torch)
  find_package(Torch REQUIRED)
endif()
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs ximgproc)
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp::yaml-cpp)
  set(TRAV_LEARNING_YAML_TARGET yaml-cpp::yaml-cpp)
else()
  set(TRAV_LEARNING_YAML_TARGET yaml-cpp)
endif()

add_library(trav_learning
  NetworkConfig.cpp
  TraversabilityNet.cpp
  ContrastiveLosses.cpp
  KMeans.cpp
  FeatureQueue.cpp
  BevDataset.cpp
  TrainingConfig.cpp
  Trainer.cpp
  ValidationScore.cpp
  ModelFiles.cpp
  ModelConfigFile.cpp
  LossCurve.cpp
  TrainingSteps.cpp
  AutoencoderTraining.cpp
  ReconstructionNet.cpp
  RegionMasks.cpp
  DistributedTraining.cpp
  DataParallel.cpp
)
add_library(trav::learning ALIAS trav_learning)
set_target_properties(trav_learning PROPERTIES EXPORT_NAME learning OUTPUT_NAME trav_learning)
set(TRAV_LEARNING_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../include)
get_filename_component(TRAV_LEARNING_INCLUDE_DIR ${TRAV_LEARNING_INCLUDE_DIR} ABSOLUTE)
target_include_directories(trav_learning PUBLIC
  $<BUILD_INTERFACE:${TRAV_LEARNING_INCLUDE_DIR}>
  $<INSTALL_INTERFACE:include>)
# Public: the API speaks at::Tensor and torch::nn modules. Torch's own flags (e.g. -D_GLIBCXX_USE_CXX11_ABI)
# travel with the target.
target_link_libraries(trav_learning
  PUBLIC ${TORCH_LIBRARIES}
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_ximgproc ${TRAV_LEARNING_YAML_TARGET})
if(TARGET trav_warnings)
  target_link_libraries(trav_learning PRIVATE $<BUILD_INTERFACE:trav_warnings>)
else()
  target_compile_options(trav_learning PRIVATE -Wall -Wextra -Wno-unused-parameter)
endif()

# Distributed training on c10d (DistributedTraining.h): LibTorch ships c10d's TCPStore and process groups, but
# its ProcessGroupGloo.hpp needs Gloo's headers (Debian: libgloo-dev) and its own macro; NCCL needs a LibTorch
# built with CUDA and NCCL's header. Without Gloo, `trav train` runs one process and says why it cannot do more.
find_path(TRAV_GLOO_INCLUDE_DIR gloo/config.h HINTS ${TORCH_INCLUDE_DIRS})
set(TRAV_DISTRIBUTED_DEFINITIONS "")
if(TRAV_GLOO_INCLUDE_DIR)
  list(APPEND TRAV_DISTRIBUTED_DEFINITIONS USE_C10D_GLOO TRAV_HAVE_C10D_GLOO)
  target_include_directories(trav_learning PRIVATE ${TRAV_GLOO_INCLUDE_DIR})
endif()
if(TORCH_CUDA_LIBRARIES OR TARGET torch_cuda)
  find_path(TRAV_NCCL_INCLUDE_DIR nccl.h HINTS ${TORCH_INCLUDE_DIRS} ENV CUDA_HOME PATH_SUFFIXES include)
  if(TRAV_NCCL_INCLUDE_DIR)
    list(APPEND TRAV_DISTRIBUTED_DEFINITIONS USE_C10D_NCCL TRAV_HAVE_C10D_NCCL)
    target_include_directories(trav_learning PRIVATE ${TRAV_NCCL_INCLUDE_DIR})
  endif()
endif()
message(STATUS "trav::learning distributed training backends: ${TRAV_DISTRIBUTED_DEFINITIONS}")
set_source_files_properties(DistributedTraining.cpp PROPERTIES
  COMPILE_DEFINITIONS "${TRAV_DISTRIBUTED_DEFINITIONS}" SKIP_PRECOMPILE_HEADERS ON)

# Parsing LibTorch's headers is half of each file's compile time (13 of 25 s for TraversabilityNet.cpp):
# parse them once for the target. -DTRAV_PRECOMPILE_HEADERS=OFF checks that every file includes what it uses.
if(NOT DEFINED TRAV_PRECOMPILE_HEADERS OR TRAV_PRECOMPILE_HEADERS)
  target_precompile_headers(trav_learning PRIVATE <ATen/ATen.h> <torch/nn/module.h>)
endif()

if(NOT TRAV_LEARNING_STANDALONE)
  set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_learning PARENT_SCOPE)
endif()
