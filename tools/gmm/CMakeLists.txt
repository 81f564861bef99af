# pickline-gmm-segment: runs the firmware's GMM-Bayes segmenter over a replay folder and writes
# the predicted label maps (for pickline-evaluate --pred-labels) and the time per frame.
add_executable(pickline-gmm-segment gmm_segment_main.cpp)
pickline_target_defaults(pickline-gmm-segment)
target_link_libraries(pickline-gmm-segment PRIVATE pickline::gmm_segmenter pickline::replay pickline::image_io)
