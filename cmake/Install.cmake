# Install rules (issue 12 item 7), included at the end of the top-level
# CMakeLists.txt so that every target exists. The package (cmake/Package.cmake,
# included below) is these rules run by CPack with the prefix /usr.
#
# Layout, with the prefix /usr (the .deb; docs/service.md):
#   /usr/bin/cmracd, cmracctl, cmracd-ident
#   /etc/cmracd/*.yaml                      the profiles (conffiles)
#   /lib/systemd/system/cmracd@.service     the unit
#   /usr/lib/sysusers.d/cmracd.conf         user and group cmracd
#   /usr/share/doc/cmracd/                  README.md, docs/*.md
# With any other prefix P (`cmake --install build/pkg --prefix /tmp/x`):
#   P/bin, P/etc/cmracd, P/lib/systemd/system, P/lib/sysusers.d, P/share/doc/cmracd,
# and the unit's /usr/bin/cmracd, /etc/cmracd and /usr/share/doc paths rewritten to P's.
#
# Why /lib/systemd/system and not /usr/lib/systemd/system: it is what Debian 12
# itself uses (`pkg-config --variable=systemdsystemunitdir systemd` prints it,
# and bookworm's debhelper installs units there). Moving units under /usr is
# trixie's transition (DEP 17); with merged /usr both are the same directory.
# sysusers.d is /usr/lib/sysusers.d on Debian 12 (pkg-config's sysusersdir).
#
# /etc and /lib depend on the prefix that is used at install time, not at
# configure time: CPack installs with the prefix /usr from a build tree
# configured with /usr/local (build/release in CI). So those files are placed
# by install(CODE) below, which decides when it runs, as GNUInstallDirs
# decides CMAKE_INSTALL_FULL_SYSCONFDIR (/usr gives /etc). DESTDIR is honoured
# (file(INSTALL) prepends it to every absolute destination).
include(GNUInstallDirs)

# Executables. cmracctl is another engineer's target (tools/cmracctl/) and
# may not exist yet in every tree.
set(_cmracd_programs cmracd cmracd-ident)
if(TARGET cmracctl)
  list(APPEND _cmracd_programs cmracctl)
endif()
install(TARGETS ${_cmracd_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Documentation: the README and every docs/*.md (service.md among them).
file(GLOB _cmracd_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${_cmracd_docs} DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The profiles, the unit and the sysusers file: see the header.
file(GLOB _cmracd_profiles CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/config/profiles/*.yaml)
list(SORT _cmracd_profiles)
set(CMRACD_INSTALLED_PROFILES ${_cmracd_profiles})  # also read by Package.cmake (conffiles)
install(CODE "
  set(_cmracd_profiles \"${_cmracd_profiles}\")
  set(_cmracd_unit \"${PROJECT_SOURCE_DIR}/systemd/cmracd@.service\")
  set(_cmracd_sysusers \"${PROJECT_SOURCE_DIR}/systemd/cmracd.sysusers\")
  set(_cmracd_staging \"${PROJECT_BINARY_DIR}/install-staging\")
")
install(CODE [[
  # The prefix as it is now: /usr under CPack DEB, whatever --prefix says otherwise.
  string(REGEX REPLACE "/+$" "" _prefix "${CMAKE_INSTALL_PREFIX}")
  if(_prefix STREQUAL "/usr" OR _prefix STREQUAL "")
    set(_etc "/etc")
    set(_unitdir "/lib/systemd/system")
    set(_sysusersdir "/usr/lib/sysusers.d")
  else()
    set(_etc "${_prefix}/etc")
    set(_unitdir "${_prefix}/lib/systemd/system")
    set(_sysusersdir "${_prefix}/lib/sysusers.d")
  endif()
  file(INSTALL DESTINATION "${_etc}/cmracd" TYPE FILE PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
       FILES ${_cmracd_profiles})
  file(INSTALL DESTINATION "${_sysusersdir}" TYPE FILE RENAME cmracd.conf FILES "${_cmracd_sysusers}")
  if(_prefix STREQUAL "/usr")
    set(_unit_file "${_cmracd_unit}")
  else()
    # The unit names /usr/bin/cmracd, /etc/cmracd and /usr/share/doc/cmracd:
    # point them at this prefix, so that what is installed runs as installed.
    file(READ "${_cmracd_unit}" _text)
    if(_prefix STREQUAL "")
      set(_bin "/bin")
      set(_doc "/share/doc/cmracd")
    else()
      set(_bin "${_prefix}/bin")
      set(_doc "${_prefix}/share/doc/cmracd")
    endif()
    string(REPLACE "/usr/bin/cmracd" "${_bin}/cmracd" _text "${_text}")
    string(REPLACE "/usr/share/doc/cmracd" "${_doc}" _text "${_text}")
    string(REPLACE "/etc/cmracd/" "${_etc}/cmracd/" _text "${_text}")
    file(MAKE_DIRECTORY "${_cmracd_staging}")
    set(_unit_file "${_cmracd_staging}/cmracd@.service")
    file(WRITE "${_unit_file}" "${_text}")
  endif()
  file(INSTALL DESTINATION "${_unitdir}" TYPE FILE PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
       FILES "${_unit_file}")
]])

include(${CMAKE_CURRENT_LIST_DIR}/Package.cmake)
