# Widget tests (QtTest + GoogleTest, QT_QPA_PLATFORM=offscreen): every *Test.cpp here.
set(CMAKE_AUTOMOC ON)
file(GLOB MTP_WIDGET_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cpp)
if(MTP_WIDGET_TESTS)
  mtp_add_gtest(NAME widgets_tests OWN_MAIN SOURCES ${MTP_WIDGET_TESTS} ${CMAKE_CURRENT_SOURCE_DIR}/QtTestMain.cpp
                DEPS mtp_widgets Qt6::Test PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen)
endif()
