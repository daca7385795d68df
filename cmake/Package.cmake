# The Debian package (CPack's DEB generator, docs/install.md): everything `cmake --install`
# lays out under /usr and /etc, plus what Debian requires of a package: the copyright file and
# changelog, maintainer scripts that create the user (sysusers.d), make the folders
# (tmpfiles.d) and reload systemd without starting anything, and the configuration as a
# conffile.
#   cmake --build build/ci && (cd build/ci && cpack -G DEB)      ->  gazed_<version>_<arch>.deb
set(gazed_deb ${PROJECT_SOURCE_DIR}/packaging/debian)
# Who answers for the package (control's Maintainer, the changelog's trailer). example.org is
# a placeholder domain (RFC 2606): a site building its own packages sets its own.
set(GAZED_DEB_MAINTAINER "gazed maintainers <gazed@example.org>" CACHE STRING
  "Maintainer of the Debian package: Name <address>")

install(FILES ${gazed_deb}/copyright DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/gazed)
# Debian policy 12.7: the changelog, gzip -9n.
set(gazed_changelog_gz ${CMAKE_BINARY_DIR}/changelog.gz)
configure_file(${gazed_deb}/changelog.in ${CMAKE_BINARY_DIR}/changelog @ONLY)
add_custom_command(OUTPUT ${gazed_changelog_gz}
  COMMAND gzip -9n -c ${CMAKE_BINARY_DIR}/changelog > ${gazed_changelog_gz}
  DEPENDS ${CMAKE_BINARY_DIR}/changelog VERBATIM)
add_custom_target(gazed_changelog ALL DEPENDS ${gazed_changelog_gz})
install(FILES ${gazed_changelog_gz} DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/gazed)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME gazed)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${GAZED_DEB_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "gaze stabilization daemon for a robot head on a Puma arm")
# CPack puts the summary first and indents every line of this.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
  "gazed reads the Puma's VAL II location stream on a serial line and drives\nthe head's pan and tilt motors on another so that both cameras stay fixed\non a LAB point while the arm moves. The package has the daemon, its\nsystemd units (one service, or one instance per head), gazectl to control\nit, and the simulator, replay and kinematics tools.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# procps: /bin/kill, which ExecReload= runs.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd, procps")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${gazed_deb}/postinst ${gazed_deb}/prerm ${gazed_deb}/postrm ${gazed_deb}/conffiles)
set(CPACK_STRIP_FILES ON)
# Only the files the install rules name: CPack must not add the folders above them (/usr,
# /etc, /lib) as entries of its own with its own modes.
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
include(CPack)
