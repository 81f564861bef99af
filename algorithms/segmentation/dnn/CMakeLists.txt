# pickline::segmentation_dnn: the OpenCV dnn segmenter (dnn_segmenter.hpp) with its model card
# reader (model_card.hpp, toml++) and the allocation-free resize in front of the net.
add_library(pickline_segmentation_dnn STATIC
  colour_resampler.cpp
  dnn_segmenter.cpp
  model_card.cpp)
add_library(pickline::segmentation_dnn ALIAS pickline_segmentation_dnn)
pickline_target_defaults(pickline_segmentation_dnn)
target_link_libraries(pickline_segmentation_dnn PUBLIC pickline::segmentation pickline::core pickline::opencv)
# toml++ header-only and without exceptions, as in firmware/config (see its CMakeLists.txt: Debian's
# compiled library carries only the throwing parser).
set_source_files_properties(model_card.cpp PROPERTIES
  COMPILE_DEFINITIONS "TOML_HEADER_ONLY=1;TOML_EXCEPTIONS=0;TOML_ENABLE_FORMATTERS=0")
target_include_directories(pickline_segmentation_dnn SYSTEM PRIVATE
  $<TARGET_PROPERTY:PkgConfig::TOMLPP,INTERFACE_INCLUDE_DIRECTORIES>)
