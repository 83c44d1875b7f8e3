# mtp_hw: every .cpp in this folder; public headers in core/include/mtp/hw/.
# stagelink_frame: the firmware's C frame codec (firmware/stagelink), so that the host driver and the
# device speak through one CRC and one parser. Private: no public header of mtp_hw includes it.
file(GLOB MTP_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME hw SOURCES ${MTP_HW_SOURCES} DEPS mtp::optics mtp::vision mtp::control mtp::command mtp::io opencv_videoio opencv_imgcodecs)
target_link_libraries(mtp_hw PRIVATE stagelink_frame)
