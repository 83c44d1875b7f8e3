# mtp_runtime: every .cpp in this folder; public headers in core/include/mtp/runtime/.
file(GLOB MTP_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME runtime SOURCES ${MTP_RUNTIME_SOURCES} DEPS mtp::hw mtp::sim mtp::vision mtp::control mtp::command mtp::io mtp::analysis Threads::Threads)
