# mtp_target: every .cpp in this folder; public headers in core/include/mtp/target/.
file(GLOB MTP_TARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME target SOURCES ${MTP_TARGET_SOURCES} DEPS mtp::geometry opencv_core opencv_imgproc)
