# vision_tests: every *Test.cpp in this folder, against mtp_vision.
file(GLOB MTP_VISION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_VISION_TESTS)
  mtp_add_gtest(NAME vision_tests SOURCES ${MTP_VISION_TESTS} DEPS mtp::vision opencv_imgcodecs)
endif()
# The held-out z-score sweep at 600 frames (PoseUncertaintyTest; ~50 s in Release): ctest -L slow.
if(TARGET vision_tests)
  add_test(NAME vision_uncertainty_sweep COMMAND vision_tests --gtest_filter=PoseUncertainty.Crosshair*)
  set_tests_properties(vision_uncertainty_sweep PROPERTIES LABELS slow ENVIRONMENT MTP_UNCERTAINTY_N=600 TIMEOUT 300)
endif()
