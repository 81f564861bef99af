# The systemd unit must pass systemd-analyze verify (with the binary path pointed at one that exists
# here: verify checks that ExecStart is executable).
if(NOT CMAKE_CROSSCOMPILING)
  find_program(PICKLINE_SYSTEMD_ANALYZE systemd-analyze)
  if(PICKLINE_SYSTEMD_ANALYZE)
    add_test(NAME Board.SystemdUnitVerifies
             COMMAND sh -c "d=$(mktemp -d) && sed 's|/usr/bin/pickline|/bin/true|' board/systemd/pickline.service > \"$d/pickline.service\" && out=$(${PICKLINE_SYSTEMD_ANALYZE} verify \"$d/pickline.service\" 2>&1); rc=$?; rm -rf \"$d\"; echo \"$out\"; [ $rc -eq 0 ] && [ -z \"$out\" ]"
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endif()
