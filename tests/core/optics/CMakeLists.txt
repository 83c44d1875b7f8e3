# optics_tests: every *Test.cpp in this folder, against mtp_optics.
file(GLOB MTP_OPTICS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_OPTICS_TESTS)
  mtp_add_gtest(NAME optics_tests SOURCES ${MTP_OPTICS_TESTS} DEPS mtp::optics opencv_imgcodecs)
endif()
