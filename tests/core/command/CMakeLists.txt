# command_tests: every *Test.cpp in this folder, against mtp_command.
file(GLOB MTP_COMMAND_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_COMMAND_TESTS)
  mtp_add_gtest(NAME command_tests SOURCES ${MTP_COMMAND_TESTS} DEPS mtp::command opencv_imgcodecs)
endif()
