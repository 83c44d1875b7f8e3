# base_tests: every *Test.cpp in this folder, against mtp_base.
file(GLOB MTP_BASE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_BASE_TESTS)
  mtp_add_gtest(NAME base_tests SOURCES ${MTP_BASE_TESTS} DEPS mtp::base opencv_imgcodecs)
endif()
