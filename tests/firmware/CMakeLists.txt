# firmware_tests: the StageLink device code (firmware/stagelink) built for the host.
mtp_add_gtest(NAME firmware_tests SOURCES StageLinkDeviceTest.cpp DEPS stagelink_device)
