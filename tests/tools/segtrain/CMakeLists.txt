# tools/segtrain (Python, /usr/bin/python3 with Debian's python3-opencv; the training test also
# python3-torch and python3-onnx, exit 77 = skipped without them).
if(NOT CMAKE_CROSSCOMPILING)
  set(_segtrain_test ${CMAKE_CURRENT_SOURCE_DIR}/test_segtrain.py)
  foreach(case LabelMeShapesTest LabelMeFromGeneratedFrameTest ClassesTest CommittedModelTest TrainFromLabelMeTest)
    string(REGEX REPLACE "Test$" "" name ${case})
    add_test(NAME SegTrain.${name} COMMAND /usr/bin/python3 ${_segtrain_test} ${case})
    set_tests_properties(SegTrain.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
endif()
