# Default profile, sample paths and icons: compiled into the GUI as a Qt resource (widgets/) and
# installed under share/mtp-workbench for the command line.
file(GLOB_RECURSE MTP_RESOURCE_FILES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/profiles/* ${CMAKE_CURRENT_SOURCE_DIR}/paths/* ${CMAKE_CURRENT_SOURCE_DIR}/icons/*)
set(MTP_RESOURCE_FILES ${MTP_RESOURCE_FILES} PARENT_SCOPE)
install(DIRECTORY profiles paths DESTINATION ${CMAKE_INSTALL_DATADIR}/mtp-workbench)
