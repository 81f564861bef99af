# The GMM trainer's own EM against scikit-learn's GaussianMixture from the same start, on the
# committed citrus scene (exit 77: scikit-learn missing, skipped).
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME GmmTrainer.EmMatchesScikitLearn
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/gmm/train_gmm.py --check-sklearn
                   --per-frame 300 --crop citrus --out ${CMAKE_CURRENT_BINARY_DIR}/check.gmm
                   ${PROJECT_SOURCE_DIR}/scenes/citrus-d435i)
  set_tests_properties(GmmTrainer.EmMatchesScikitLearn PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
