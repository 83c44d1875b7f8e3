# hw_tests: every *Test.cpp in this folder, against mtp_hw.
file(GLOB MTP_HW_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_HW_TESTS)
  mtp_add_gtest(NAME hw_tests SOURCES ${MTP_HW_TESTS} DEPS mtp::hw opencv_imgcodecs stagelink_device)
endif()
