# mtp_control: every .cpp in this folder; public headers in core/include/mtp/control/.
file(GLOB MTP_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME control SOURCES ${MTP_CONTROL_SOURCES} DEPS mtp::geometry)
