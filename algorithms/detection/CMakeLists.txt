# pickline::detection: detections from a YOLOv5-layout output (yolo_decoder.hpp) and their 3D
# centres from registered depth (box_centres.hpp) — litchi long/close paper Sec. 2.4.
add_library(pickline_detection STATIC
  box_centres.cpp
  yolo_decoder.cpp)
add_library(pickline::detection ALIAS pickline_detection)
pickline_target_defaults(pickline_detection)
target_link_libraries(pickline_detection PUBLIC pickline::registration pickline::core)

# pickline::detection_dnn: the OpenCV dnn detector (dnn_detector.hpp), on the model loading and
# input pieces it shares with the DNN segmenter (pickline::dnn_model).
add_library(pickline_detection_dnn STATIC dnn_detector.cpp)
add_library(pickline::detection_dnn ALIAS pickline_detection_dnn)
pickline_target_defaults(pickline_detection_dnn)
target_link_libraries(pickline_detection_dnn PUBLIC pickline::detection pickline::dnn_model pickline::opencv)
