# mtp_vision: every .cpp in this folder; public headers in core/include/mtp/vision/.
file(GLOB MTP_VISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME vision SOURCES ${MTP_VISION_SOURCES} DEPS mtp::optics opencv_core opencv_imgproc opencv_imgcodecs)
