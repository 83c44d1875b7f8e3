# calib_tests: every *Test.cpp in this folder, against mtp_calib.
file(GLOB MTP_CALIB_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_CALIB_TESTS)
  mtp_add_gtest(NAME calib_tests SOURCES ${MTP_CALIB_TESTS} DEPS mtp::calib opencv_imgcodecs stagelink_device)
endif()
