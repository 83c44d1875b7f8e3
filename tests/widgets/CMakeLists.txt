# Widget tests (QtTest + GoogleTest, QT_QPA_PLATFORM=offscreen): every *Test.cpp here.
set(CMAKE_AUTOMOC ON)
file(GLOB MTP_WIDGET_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_WIDGET_TESTS)
  mtp_add_gtest(NAME widgets_tests OWN_MAIN SOURCES ${MTP_WIDGET_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/QtTestMain.cpp
                DEPS mtp_widgets Qt6::Test stagelink_device PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen)
  # The StageLink tests run `mtp stage-emulator` (MTP_CLI) as a child process.
  target_compile_definitions(widgets_tests PRIVATE MTP_CLI="$<TARGET_FILE:mtp>")
  add_dependencies(widgets_tests mtp)
  # The e-stop over a pty, alone: other tests' real-time threads delay the pty's kernel worker.
  add_test(NAME widgets_estop_pty
           COMMAND widgets_tests --gtest_filter=WorkbenchStage.TheEStopReachesTheDeviceOutputWithinTwoPeriodsOverAPty)
  set_tests_properties(widgets_estop_pty PROPERTIES RUN_SERIAL TRUE TIMEOUT 120
                       ENVIRONMENT "QT_QPA_PLATFORM=offscreen;MTP_SERIAL_TESTS=1")
endif()

# mtp-workbench answers --help and --version without a display (no DISPLAY, WAYLAND_DISPLAY or
# QT_QPA_PLATFORM): exit status 0 and the usage / version on stdout.
if(TARGET mtp-workbench)
  add_test(NAME workbench_help_without_display
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/workbench-without-display.sh $<TARGET_FILE:mtp-workbench> --help
                   "Usage: .*--autorun")
  add_test(NAME workbench_version_without_display
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/workbench-without-display.sh $<TARGET_FILE:mtp-workbench> --version
                   "mtp-workbench [0-9]+[.][0-9]+.*commit")
endif()
