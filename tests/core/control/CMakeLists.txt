# control_tests: every *Test.cpp in this folder, against mtp_control.
file(GLOB MTP_CONTROL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_CONTROL_TESTS)
  mtp_add_gtest(NAME control_tests SOURCES ${MTP_CONTROL_TESTS} DEPS mtp::control opencv_imgcodecs)
endif()
