# sim_tests: every *Test.cpp in this folder, against mtp_sim.
file(GLOB MTP_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_SIM_TESTS)
  mtp_add_gtest(NAME sim_tests SOURCES ${MTP_SIM_TESTS} DEPS mtp::sim)
endif()
