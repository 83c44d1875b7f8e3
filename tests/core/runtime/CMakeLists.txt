# runtime_tests: every *Test.cpp in this folder, against mtp_runtime.
file(GLOB MTP_RUNTIME_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_RUNTIME_TESTS)
  mtp_add_gtest(NAME runtime_tests SOURCES ${MTP_RUNTIME_TESTS} DEPS mtp::runtime opencv_imgcodecs stagelink_device)
endif()
