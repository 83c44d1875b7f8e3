# geometry_tests: every *Test.cpp in this folder, against mtp_geometry.
file(GLOB MTP_GEOMETRY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_GEOMETRY_TESTS)
  mtp_add_gtest(NAME geometry_tests SOURCES ${MTP_GEOMETRY_TESTS} DEPS mtp::geometry opencv_imgcodecs)
endif()
