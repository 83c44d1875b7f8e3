# mtp_sysid: every .cpp in this folder; public headers in core/include/mtp/sysid/.
file(GLOB MTP_SYSID_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME sysid SOURCES ${MTP_SYSID_SOURCES} DEPS mtp::control)
