# mtp_base: every .cpp in this folder; public headers in core/include/mtp/base/.
file(GLOB MTP_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME base SOURCES ${MTP_BASE_SOURCES} DEPS )
