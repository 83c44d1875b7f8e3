# Command-line integration tests: every *Test.cpp here runs the built `mtp` as a child process
# (MTP_CLI is its path).
file(GLOB MTP_APP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_APP_TESTS)
  # mtp::hw: the camera tests write their own small videos (tests/core/runtime/StartSceneVideo.h).
  mtp_add_gtest(NAME app_tests SOURCES ${MTP_APP_TESTS} DEPS mtp::io mtp::hw mtp::sim mtp::command)
  target_compile_definitions(app_tests PRIVATE MTP_CLI="$<TARGET_FILE:mtp>")
  add_dependencies(app_tests mtp)
endif()
