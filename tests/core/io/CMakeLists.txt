mtp_add_gtest(NAME io_tests SOURCES SetupLoaderTest.cpp DEPS mtp::io)
