# Desktop integration and the .deb (cpack -G DEB from the build directory).
if(MTP_BUILD_GUI)
  install(FILES mtp-workbench.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/mtp-workbench.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  install(FILES io.github.mtp_workbench.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
endif()

# /usr/share/doc/mtp-workbench (copyright, changelog.gz) and the man pages mtp(1), mtp-workbench(1),
# gzipped with -9n (no name or time stamp: the same bytes every build). Component "doc", so
# tests/packaging can install them alone (`cmake --install --component doc`); the .deb has them all.
find_program(MTP_GZIP gzip REQUIRED)
set(MTP_DOC_DIR ${CMAKE_CURRENT_BINARY_DIR}/doc)
set(MTP_DOC_FILES)
foreach(src changelog man/mtp.1 man/mtp-workbench.1)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${MTP_DOC_DIR}/${name}.gz
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${src} ${MTP_DOC_DIR}/${name}
                     COMMAND ${MTP_GZIP} -9nf ${MTP_DOC_DIR}/${name}
                     DEPENDS ${src} VERBATIM)
  list(APPEND MTP_DOC_FILES ${MTP_DOC_DIR}/${name}.gz)
endforeach()
add_custom_target(mtp_docs ALL DEPENDS ${MTP_DOC_FILES})
install(FILES copyright ${MTP_DOC_DIR}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT doc)
install(FILES ${MTP_DOC_DIR}/mtp.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT doc)
if(MTP_BUILD_GUI)
  install(FILES ${MTP_DOC_DIR}/mtp-workbench.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT doc)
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
