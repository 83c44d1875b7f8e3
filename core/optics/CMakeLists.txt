# mtp_optics: every .cpp in this folder; public headers in core/include/mtp/optics/.
file(GLOB MTP_OPTICS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME optics SOURCES ${MTP_OPTICS_SOURCES} DEPS mtp::target opencv_core opencv_imgproc)
