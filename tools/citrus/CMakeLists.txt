# pickline-citrus-features: runs the citrus fruit pipeline over replay folders (truth labels or the
# GMM-Bayes segmenter's) and writes every cluster's features for tools/citrus/train_svm.py.
add_executable(pickline-citrus-features citrus_features_main.cpp)
pickline_target_defaults(pickline-citrus-features)
target_link_libraries(pickline-citrus-features PRIVATE pickline::citrus_fruit pickline::gmm_segmenter
                      pickline::replay pickline::image_io)
