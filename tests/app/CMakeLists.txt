# Command-line integration tests: every *Test.cpp here runs the built `mtp` as a child process
# (MTP_CLI is its path).
file(GLOB MTP_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_APP_TESTS)
  # mtp::hw: the camera tests write their own small videos (tests/core/runtime/StartSceneVideo.h).
  mtp_add_gtest(NAME app_tests SOURCES ${MTP_APP_TESTS} DEPS mtp::io mtp::hw mtp::sim mtp::command)
  target_compile_definitions(app_tests PRIVATE MTP_CLI="$<TARGET_FILE:mtp>")
  add_dependencies(app_tests mtp)
endif()
# The GigE loopback clock test at its full length (60 s at 60 Hz): ctest -L slow.
if(MTP_APP_TESTS AND MTP_WITH_ARAVIS)
  add_test(NAME app_gige_clock_drift_60s
           COMMAND app_tests --gtest_filter=GigeLoopback.MidExposureStaysWithin0p2msOfTheTruthWithA100ppmClock)
  set_tests_properties(app_gige_clock_drift_60s PROPERTIES LABELS slow TIMEOUT 180 ENVIRONMENT MTP_GIGE_DRIFT_TEST_S=60)
  # The closed loop over GigE (`mtp simulate --camera-transport gige`) against the direct camera.
  add_test(NAME app_gige_closed_loop
           COMMAND app_tests --gtest_filter=SimulateGige.HysteresisAt60HzOverGigeStaysWithin5umAndWithin20PercentOfTheDirectCamera)
  # Not in the default suite: on a loaded machine a run can still end on vision_loss when the host
# starves the camera or vision thread (issue #16); run it with `ctest -L unstable`.
set_tests_properties(app_gige_closed_loop PROPERTIES LABELS "slow;unstable" TIMEOUT 120 ENVIRONMENT MTP_GIGE_LOOP_TEST=1)
endif()
# The identification through `mtp stage-emulator` at its device's pace (about a minute): ctest -L slow.
if(MTP_APP_TESTS)
  add_test(NAME app_calibrate_sysid_stage
           COMMAND app_tests --gtest_filter=CalibrateCommandStage.SysidThroughTheEmulatorIdentifiesTheDevicesPlant)
  set_tests_properties(app_calibrate_sysid_stage PROPERTIES LABELS slow TIMEOUT 300 ENVIRONMENT MTP_SLOW_TESTS=1)
endif()
# `mtp --version` and `mtp-workbench --version` name the commit the binaries were built from.
add_test(NAME mtp_version_names_the_commit
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/version-names-the-commit.sh $<TARGET_FILE:mtp> ${PROJECT_SOURCE_DIR})
if(TARGET mtp-workbench)
  add_test(NAME workbench_version_names_the_commit
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/version-names-the-commit.sh $<TARGET_FILE:mtp-workbench>
                   ${PROJECT_SOURCE_DIR})
endif()
