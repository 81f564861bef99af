# pickline::overlay draws truth and targets over a colour image; pickline-overlay is its command
# line (docs/evaluation.md). Needs the evaluator's readers and OpenCV imgproc.
if(NOT TARGET pickline::evaluation)
  return()
endif()

add_library(pickline_overlay STATIC overlay_cli.cpp overlay_drawing.cpp)
add_library(pickline::overlay ALIAS pickline_overlay)
pickline_target_defaults(pickline_overlay)
target_link_libraries(pickline_overlay
  PUBLIC pickline::evaluation pickline::replay pickline::core
  PRIVATE pickline::opencv pickline::image_io)

add_executable(pickline-overlay overlay_main.cpp)
pickline_target_defaults(pickline-overlay)
target_link_libraries(pickline-overlay PRIVATE pickline::overlay)
