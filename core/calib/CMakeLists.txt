# mtp_calib: every .cpp in this folder; public headers in core/include/mtp/calib/.
file(GLOB MTP_CALIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME calib SOURCES ${MTP_CALIB_SOURCES} DEPS mtp::runtime mtp::sysid mtp::analysis)
