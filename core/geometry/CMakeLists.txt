# mtp_geometry: every .cpp in this folder; public headers in core/include/mtp/geometry/.
file(GLOB MTP_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mtp_core_library(NAME geometry SOURCES ${MTP_GEOMETRY_SOURCES} DEPS Eigen3::Eigen mtp::base)
