# vision_tests: every *Test.cpp in this folder, against mtp_vision.
file(GLOB MTP_VISION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_VISION_TESTS)
  mtp_add_gtest(NAME vision_tests SOURCES ${MTP_VISION_TESTS} DEPS mtp::vision opencv_imgcodecs)
endif()
