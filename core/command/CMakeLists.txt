# mtp_command: every .cpp in this folder; public headers in core/include/mtp/command/.
file(GLOB MTP_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME command SOURCES ${MTP_COMMAND_SOURCES} DEPS mtp::target mtp::optics)
