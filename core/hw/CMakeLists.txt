# mtp_hw: every .cpp in this folder; public headers in core/include/mtp/hw/.
file(GLOB MTP_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME hw SOURCES ${MTP_HW_SOURCES} DEPS mtp::optics mtp::vision mtp::control mtp::command mtp::io opencv_videoio opencv_imgcodecs)
