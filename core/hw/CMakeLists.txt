# mtp_hw: every .cpp in this folder; public headers in core/include/mtp/hw/.
# stagelink_frame: the firmware's C frame codec (firmware/stagelink), so that the host driver and the
# device speak through one CRC and one parser. Private: no public header of mtp_hw includes it.
# GenICam cameras (Aravis*.cpp) build when aravis-0.8 is found (MTP_WITH_ARAVIS, default ON then);
# they define MTP_HAVE_ARAVIS for the code that opens them.
file(GLOB MTP_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ARAVIS QUIET IMPORTED_TARGET aravis-0.8)
endif()
option(MTP_WITH_ARAVIS "GenICam cameras through Aravis 0.8 (libaravis-dev)" ${ARAVIS_FOUND})
if(MTP_WITH_ARAVIS AND NOT ARAVIS_FOUND)
  message(FATAL_ERROR "MTP_WITH_ARAVIS is ON but pkg-config finds no aravis-0.8 (install libaravis-dev libusb-1.0-0-dev)")
endif()
if(NOT MTP_WITH_ARAVIS)
  list(FILTER MTP_HW_SOURCES EXCLUDE REGEX "/Aravis[^/]*\\.cpp$")
endif()
mtp_core_library(NAME hw SOURCES ${MTP_HW_SOURCES} DEPS mtp::optics mtp::vision mtp::control mtp::command mtp::io opencv_videoio opencv_imgcodecs)
target_link_libraries(mtp_hw PRIVATE stagelink_frame)
if(MTP_WITH_ARAVIS)
  target_link_libraries(mtp_hw PRIVATE PkgConfig::ARAVIS)
  target_compile_definitions(mtp_hw PUBLIC MTP_HAVE_ARAVIS=1)
endif()
