mtp_add_gtest(NAME geometry_tests SOURCES Pose2Test.cpp DEPS mtp::geometry)
