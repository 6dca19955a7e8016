# trav::online — section III-D: the prototype queue built while driving (Chinese-restaurant process with
# momentum updates), traversability as similarity to it, and its projection into odom-frame maps for the
# planners. LibTorch for the feature tensors; core and bev for the grids.
add_library(trav_online AllocatorTuning.cpp PrototypeBank.cpp SimilarityKernel.cpp OdomMapProjection.cpp TraversabilityCostLayer.cpp TrainingPrototypes.cpp
  SimilarityMapping.cpp)
add_library(trav::online ALIAS trav_online)
set_target_properties(trav_online PROPERTIES EXPORT_NAME online OUTPUT_NAME trav_online)
target_include_directories(trav_online PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trav_online
  PUBLIC trav_learning trav_core trav_bev trav_labels trav_eval opencv_core
  PRIVATE trav_io opencv_imgproc nlohmann_json::nlohmann_json $<BUILD_INTERFACE:trav_warnings>)

trav_precompile_libtorch(trav_online PrototypeBank.cpp SimilarityKernel.cpp TraversabilityCostLayer.cpp
  TrainingPrototypes.cpp)

set(TRAV_EXPORTED_TARGETS ${TRAV_EXPORTED_TARGETS} trav_online PARENT_SCOPE)
