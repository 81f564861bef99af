# tools/dettrain (Python, /usr/bin/python3 with Debian's python3-opencv and python3-scipy; the
# training test also python3-torch and python3-onnx, exit 77 = skipped without them).
if(NOT CMAKE_CROSSCOMPILING)
  set(_dettrain_test ${CMAKE_CURRENT_SOURCE_DIR}/test_dettrain.py)
  foreach(case AveragePrecisionTest DecodeTest TruthBoxesTest SurveyScoreTest CommittedModelTest TrainSmokeTest)
    string(REGEX REPLACE "Test$" "" name ${case})
    add_test(NAME DetTrain.${name} COMMAND /usr/bin/python3 ${_dettrain_test} ${case})
    set_tests_properties(DetTrain.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
