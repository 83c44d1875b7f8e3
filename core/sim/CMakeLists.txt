# mtp_sim: every .cpp in this folder; public headers in core/include/mtp/sim/.
file(GLOB MTP_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME sim SOURCES ${MTP_SIM_SOURCES} DEPS mtp::hw mtp::optics mtp::control mtp::target mtp::io)
