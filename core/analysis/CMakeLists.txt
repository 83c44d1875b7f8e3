# mtp_analysis: every .cpp in this folder; public headers in core/include/mtp/analysis/.
file(GLOB MTP_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME analysis SOURCES ${MTP_ANALYSIS_SOURCES} DEPS mtp::control)
