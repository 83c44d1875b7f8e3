# Desktop integration and the .deb (cpack -G DEB from the build directory).
if(MTP_BUILD_GUI)
  install(FILES mtp-workbench.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/mtp-workbench.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  install(FILES io.github.mtp_workbench.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
endif()

set(CPACK_PACKAGE_NAME "mtp-workbench")
set(CPACK_PACKAGE_VENDOR "MTP Workbench developers")
set(CPACK_PACKAGE_CONTACT "MTP Workbench developers <dev@mtp-workbench.local>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Shared-library dependencies come from dpkg-shlibdeps; these are loaded at run time as plugins
# (platform plugins, the SVG icon engine for the window/desktop icon).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins, libqt6svg6")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "xvfb, xauth")
set(CPACK_PACKAGE_DESCRIPTION "MTP Workbench (mtp-workbench, GUI) and the mtp command-line tool: camera-measured pose of a
dynamic LCD target, a 1 kHz position loop with a Smith predictor, calibration and reports;
a built-in simulation runs everything without hardware.")
set(CPACK_STRIP_FILES ON)
include(CPack)
