mtp_add_gtest(NAME optics_tests SOURCES CameraModelTest.cpp DEPS mtp::optics)
