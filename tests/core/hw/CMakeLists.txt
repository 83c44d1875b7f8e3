# hw_tests: every *Test.cpp in this folder, against mtp_hw (Aravis*Test.cpp only with MTP_WITH_ARAVIS).
file(GLOB MTP_HW_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(NOT MTP_WITH_ARAVIS)
  list(FILTER MTP_HW_TESTS EXCLUDE REGEX "/Aravis[^/]*Test\\.cpp$")
endif()
if(MTP_HW_TESTS)
  mtp_add_gtest(NAME hw_tests SOURCES ${MTP_HW_TESTS} DEPS mtp::hw opencv_imgcodecs nlohmann_json::nlohmann_json stagelink_device)
endif()
