# sysid_tests: every *Test.cpp in this folder, against mtp_sysid.
file(GLOB MTP_SYSID_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_SYSID_TESTS)
  mtp_add_gtest(NAME sysid_tests SOURCES ${MTP_SYSID_TESTS} DEPS mtp::sysid opencv_imgcodecs)
endif()
