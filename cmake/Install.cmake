# Installation of everything that is not a target: the systemd units, the sysusers.d entry, the
# default configuration and the documentation. The programs (gazed, gazectl, gazekin, gazesim)
# install themselves from their own folders. docs/install.md describes the layout and its use.
#
# The units name /usr/bin/gazed and /etc/gazed/gazed.yaml, so a package is built with
#   cmake --install <build> --prefix /usr        (plus DESTDIR=<staging folder> when packaging)
include(GNUInstallDirs)

install(FILES
  ${PROJECT_SOURCE_DIR}/systemd/gazed.service
  ${PROJECT_SOURCE_DIR}/systemd/gazed@.service
  DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/gazed.sysusers.conf
  DESTINATION lib/sysusers.d RENAME gazed.conf)
install(FILES ${PROJECT_SOURCE_DIR}/systemd/gazed.tmpfiles.conf
  DESTINATION lib/tmpfiles.d RENAME gazed.conf)

file(GLOB gazed_doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${gazed_doc_pages}
  DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/gazed)

# The default configuration. An absolute CMAKE_INSTALL_SYSCONFDIR is used as given. A relative one
# (GNUInstallDirs' "etc") is resolved when installing, against the prefix used then, with the rule
# GNUInstallDirs applies at configure time: prefix /usr -> /etc, any other prefix -> <prefix>/etc.
# So `cmake --install <build> --prefix /usr` puts it at /etc/gazed/gazed.yaml, where the units look,
# whatever prefix the build was configured with. An existing gazed.yaml that differs (local edits)
# is kept; the new default goes next to it as gazed.yaml.default.
if(IS_ABSOLUTE "${CMAKE_INSTALL_SYSCONFDIR}")
  set(gazed_etc_code "set(gazed_etc \"${CMAKE_INSTALL_SYSCONFDIR}\")")
else()
  set(gazed_etc_code "
  if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
    set(gazed_etc \"/${CMAKE_INSTALL_SYSCONFDIR}\")
  else()
    set(gazed_etc \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}\")
  endif()")
endif()
install(CODE "${gazed_etc_code}
  set(gazed_config_dir \"\${gazed_etc}/gazed\")
  set(gazed_config_src \"${PROJECT_SOURCE_DIR}/config/gazed.yaml\")
  set(gazed_config_name gazed.yaml)
  # file(INSTALL) puts DESTDIR in front of the destination itself; the check for edits must too.
  if(EXISTS \"\$ENV{DESTDIR}\${gazed_config_dir}/gazed.yaml\")
    file(READ \"\$ENV{DESTDIR}\${gazed_config_dir}/gazed.yaml\" gazed_old)
    file(READ \"\${gazed_config_src}\" gazed_new)
    if(NOT gazed_old STREQUAL gazed_new)
      message(STATUS \"Keeping the edited \$ENV{DESTDIR}\${gazed_config_dir}/gazed.yaml; the default goes to gazed.yaml.default\")
      set(gazed_config_name gazed.yaml.default)
    endif()
  endif()
  file(INSTALL \"\${gazed_config_src}\" DESTINATION \"\${gazed_config_dir}\" RENAME \${gazed_config_name})
")
