# pickline::evaluation: ground truth and targets readers, one-to-one matching and the papers'
# metrics (docs/evaluation.md); pickline-evaluate is its command line. Host tool, but it only
# needs core, image_io, replay and nlohmann_json, so it cross-builds too.
if(NOT TARGET nlohmann_json::nlohmann_json)
  message(STATUS "pickline-evaluate: nlohmann_json not found, not built")
  return()
endif()

add_library(pickline_evaluation STATIC
  assignment.cpp
  close_shot_metrics.cpp
  dataset.cpp
  detection_counts.cpp
  evaluate_cli.cpp
  evaluation.cpp
  fruit_metrics.cpp
  json_fields.cpp
  line_geometry.cpp
  line_metrics.cpp
  png_images.cpp
  report_json.cpp
  report_table.cpp
  segmentation_metrics.cpp
  statistics.cpp
  targets_file.cpp
  timing_metrics.cpp
  truth.cpp)
add_library(pickline::evaluation ALIAS pickline_evaluation)
pickline_target_defaults(pickline_evaluation)
target_link_libraries(pickline_evaluation
  PUBLIC pickline::core pickline::replay nlohmann_json::nlohmann_json
  PRIVATE pickline::image_io)

add_executable(pickline-evaluate evaluate_main.cpp)
pickline_target_defaults(pickline-evaluate)
target_link_libraries(pickline-evaluate PRIVATE pickline::evaluation)
