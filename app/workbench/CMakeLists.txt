add_executable(mtp-workbench main.cpp)
target_link_libraries(mtp-workbench PRIVATE mtp_widgets)
mtp_target_defaults(mtp-workbench)
install(TARGETS mtp-workbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
