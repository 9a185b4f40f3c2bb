# The Debian package of IMU Workbench (included from the top-level CMakeLists.txt).
#
#   cmake --preset release && cmake --build --preset release
#   (cd build/release && cpack -G DEB)        # -> imu-workbench_0.1.0_amd64.deb
#
# Contents: both executables (installed by app/CMakeLists.txt), the datasheet profiles, the
# desktop file, AppStream metainfo, the hicolor icon set, the MIME type of our session files and
# the man pages, all under one reverse-DNS id. Dependencies come from dpkg-shlibdeps.
# See packaging/README.md; packaging/ci-package-check.sh builds, installs and checks it.
include(GNUInstallDirs)

set(IMUWB_APP_ID "io.github.imuwb.ImuWorkbench")
set(_res ${CMAKE_CURRENT_LIST_DIR}/../resources)

install(FILES ${_res}/desktop/${IMUWB_APP_ID}.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${_res}/desktop/${IMUWB_APP_ID}.metainfo.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${_res}/desktop/${IMUWB_APP_ID}.mime.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME ${IMUWB_APP_ID}.xml)
install(DIRECTORY ${_res}/icons/hicolor DESTINATION ${CMAKE_INSTALL_DATADIR}/icons
        FILES_MATCHING PATTERN "*.png" PATTERN "*.svg")
install(FILES ${CMAKE_CURRENT_LIST_DIR}/../docs/man/imuwb.1
              ${CMAKE_CURRENT_LIST_DIR}/../docs/man/imu-workbench.1
        DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "imu-workbench")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "IMU Workbench")
set(CPACK_PACKAGE_CONTACT "IMU Workbench developers <imu-workbench@example.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "characterise an inertial sensor (VectorNav VN-100)")
set(CPACK_PACKAGE_DESCRIPTION
    "IMU Workbench records a VectorNav VN-100 or reads existing recordings (raw logs, CSV, ROS 1 "
    "and ROS 2 bags, MATLAB files) and computes statistics, Allan deviations with confidence "
    "intervals and the IEEE 952 noise parameters, compares them with the datasheet, and writes "
    "lab reports and Kalibr/OpenVINS noise models. Desktop application (imu-workbench) and "
    "headless command line (imuwb).")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE ${PROJECT_HOMEPAGE_URL})
# Runtime libraries (Qt 6, matio, HDF5, ROS bag storage, sqlite, zstd, lz4, ...) from the ELF
# files themselves.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# A font for reports drawn on the offscreen platform; the MIME and icon caches are refreshed by
# the dpkg triggers of shared-mime-info and the icon theme.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fonts-dejavu-core, shared-mime-info, desktop-file-utils")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "poppler-utils")
set(CPACK_STRIP_FILES ON)
include(CPack)
