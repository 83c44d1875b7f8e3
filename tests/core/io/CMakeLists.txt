# io_tests: every *Test.cpp in this folder, against mtp_io.
file(GLOB MTP_IO_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_IO_TESTS)
  mtp_add_gtest(NAME io_tests SOURCES ${MTP_IO_TESTS} DEPS mtp::io opencv_imgcodecs)
endif()
