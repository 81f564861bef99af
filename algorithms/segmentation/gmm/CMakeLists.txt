# pickline::gmm_segmenter: the citrus paper's GMM-Bayes colour segmenter (Sec. 2.2.2), evaluated
# per pixel through a lookup table built at start-up.
add_library(pickline_gmm_segmenter STATIC
  gmm_model.cpp
  gmm_segmenter.cpp)
add_library(pickline::gmm_segmenter ALIAS pickline_gmm_segmenter)
pickline_target_defaults(pickline_gmm_segmenter)
target_link_libraries(pickline_gmm_segmenter PUBLIC pickline::segmentation pickline::core)
