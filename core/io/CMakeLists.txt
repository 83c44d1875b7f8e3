# mtp_io: every .cpp in this folder; public headers in core/include/mtp/io/.
file(GLOB MTP_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME io SOURCES ${MTP_IO_SOURCES} DEPS mtp::optics mtp::target mtp::control nlohmann_json::nlohmann_json SQLite::SQLite3)
