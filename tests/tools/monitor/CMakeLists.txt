# pickline-monitor reads the candump log pickline's CAN link writes (classic and FD) and prints
# every field of the survey's messages: FRAME's survey id, BUNCH's robot-frame approach and PCA box.
if(NOT CMAKE_CROSSCOMPILING)
  foreach(mode classic fd)
    add_test(NAME Monitor.PrintsSurveyBunchFields.${mode}
             COMMAND sh -c "set -e; log=\"${CMAKE_CURRENT_BINARY_DIR}/monitor-${mode}.log\"; $<TARGET_FILE:pickline_can_log_sample> ${mode} \"$log\" \"$log.json\"; out=$($<TARGET_FILE:pickline-monitor> --candump \"$log\"); echo \"$out\"; echo \"$out\" | grep -F 'FRAME 3001 ok profile=bunch_survey t=5000ms lines=0 fruits=0 bunches=1 latency=38ms survey=17' && echo \"$out\" | grep -F 'BUNCH survey=17 frame=3001 #0 camera box=(-60.0,-40.5,1050.0)..(55.0,70.0,1120.0)mm approach=(-2.5,-40.5,950.0)mm approach_base=(40.5,247.5,1350.0)mm fruits=11 order=0 obb centre=(-1.3,14.8,1085.0)mm half=(62.5,55.3,20.0)mm axis0=(0.6000,0.0000,-0.8000) axis1=(0.0000,1.0000,0.0000)'")
  endforeach()
endif()
