# pickline::dnn_model: what every OpenCV dnn model of pickline shares, the DNN segmenter's and the
# DNN detector's (algorithms/detection): the model card reader (model_card.hpp, toml++), loading a
# model with its card and sha256 (onnx_model.hpp), and the allocation-free resize and
# normalisation in front of the net (colour_resampler.hpp, net_input.hpp).
add_library(pickline_dnn_model STATIC
  colour_resampler.cpp
  model_card.cpp
  net_input.cpp
  onnx_model.cpp)
add_library(pickline::dnn_model ALIAS pickline_dnn_model)
pickline_target_defaults(pickline_dnn_model)
target_link_libraries(pickline_dnn_model PUBLIC pickline::core pickline::opencv)
# toml++ header-only and without exceptions, as in firmware/config (see its CMakeLists.txt: Debian's
# compiled library carries only the throwing parser).
set_source_files_properties(model_card.cpp PROPERTIES
  COMPILE_DEFINITIONS "TOML_HEADER_ONLY=1;TOML_EXCEPTIONS=0;TOML_ENABLE_FORMATTERS=0")
target_include_directories(pickline_dnn_model SYSTEM PRIVATE
  $<TARGET_PROPERTY:PkgConfig::TOMLPP,INTERFACE_INCLUDE_DIRECTORIES>)

# pickline::segmentation_dnn: the OpenCV dnn segmenter (dnn_segmenter.hpp).
add_library(pickline_segmentation_dnn STATIC dnn_segmenter.cpp)
add_library(pickline::segmentation_dnn ALIAS pickline_segmentation_dnn)
pickline_target_defaults(pickline_segmentation_dnn)
target_link_libraries(pickline_segmentation_dnn PUBLIC pickline::dnn_model pickline::segmentation pickline::core
                      pickline::opencv)
