# target_tests: every *Test.cpp in this folder, against mtp_target.
file(GLOB MTP_TARGET_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_TARGET_TESTS)
  mtp_add_gtest(NAME target_tests SOURCES ${MTP_TARGET_TESTS} DEPS mtp::target opencv_imgcodecs)
endif()
