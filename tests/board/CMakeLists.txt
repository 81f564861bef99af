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

# The deploy command in dry-run: every step it would take, with the package and host in place.
add_test(NAME Board.DeployDryRun
         COMMAND sh -c "d=$(mktemp -d) && touch \"$d/pickline_0.1.0_arm64.deb\" && out=$(board/deploy.sh --dry-run --user crew board-7 \"$d/pickline_0.1.0_arm64.deb\") && rm -rf \"$d\" && echo \"$out\" && echo \"$out\" | grep -q 'scp -P 22 -o BatchMode=yes .*pickline_0.1.0_arm64.deb crew@board-7:/tmp/pickline_0.1.0_arm64.deb' && echo \"$out\" | grep -q 'dpkg -i /tmp/pickline_0.1.0_arm64.deb' && echo \"$out\" | grep -q 'is-active' && ! board/deploy.sh --dry-run 2>/dev/null"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The far survey's host configuration starts up with the committed demo detector and its card.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME Board.HostReplayBunchSurveyStartsWithTheDemoDetector
           COMMAND pickline --config board/host-replay/bunch_survey.toml --replay scenes/litchi-kinect-v2 --check
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Board.HostReplayBunchSurveyStartsWithTheDemoDetector PROPERTIES
                       PASS_REGULAR_EXPRESSION "detector: dnn-detector [^\n]*models/det/demo-det\\.onnx")
endif()
