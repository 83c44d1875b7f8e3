# analysis_tests: every *Test.cpp in this folder, against mtp_analysis.
file(GLOB MTP_ANALYSIS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_ANALYSIS_TESTS)
  mtp_add_gtest(NAME analysis_tests SOURCES ${MTP_ANALYSIS_TESTS} DEPS mtp::analysis opencv_imgcodecs)
endif()
