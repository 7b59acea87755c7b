# The Debian package (issue 12 item 7): `cpack -G DEB` in a configured build
# tree (scripts/package.sh; CI reuses build/release) gives
# cmracd_<version>_<arch>.deb from the install rules of cmake/Install.cmake.
#
#   dpkg-shlibdeps computes the library dependencies (libyaml-cpp0.7,
#     libsystemd0, libspdlog1.10, libfmt9, libstdc++6, libc6, ...);
#   /etc/cmracd/*.yaml are conffiles: an upgrade keeps a bench's edited profile
#     (dpkg asks, or keeps it with --force-confold);
#   the maintainer scripts (cmake/debian/) create user and group cmracd and
#     reload systemd, and never start, restart or enable an instance: a bench
#     is commissioned by hand first (docs/service.md).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME cmracd)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "cmracd")
set(CMRACD_PACKAGE_MAINTAINER "cmracd maintainers <maintainers@users.noreply.cmracd.example>"
    CACHE STRING "Maintainer: field of the Debian package")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CMRACD_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time adaptive load-control daemon for engine test benches")
# CPack indents the continuation lines and writes " ." for the empty one.
set(CPACK_PACKAGE_DESCRIPTION
    "cmracd runs one fixed-rate control loop (1 ms for a water-brake dynamometer,
0.25 s for an air heater): it reads the load cell or thermocouples through a HAL
driver (simulated bench, SocketCAN), runs a direct MRAC or a combined MRAC with
an online identifier (RLS, RIV, SL), and drives the actuator through saturation,
rate limits and a supervisor with a latched safe state.

The package has the daemon, its operator client cmracctl, the identification
tool cmracd-ident, the systemd unit cmracd@.service (one instance per profile
in /etc/cmracd) and the user and group cmracd. No instance is started.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# cmracd_0.1.0_amd64.deb (the architecture from dpkg --print-architecture).
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Beyond the libraries: postinst needs systemd-sysusers (package systemd), or
# adduser where systemd is not installed; the unit's ExecReload= runs
# /bin/kill (procps).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd | adduser, procps")
# Stripped executables (the build tree keeps its debug information).
set(CPACK_STRIP_FILES ON)

# conffiles: every installed profile, by its path on the target system.
set(_cmracd_conffiles "")
foreach(_profile IN LISTS CMRACD_INSTALLED_PROFILES)
  get_filename_component(_name "${_profile}" NAME)
  string(APPEND _cmracd_conffiles "/etc/cmracd/${_name}\n")
endforeach()
file(WRITE "${PROJECT_BINARY_DIR}/debian/conffiles" "${_cmracd_conffiles}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    "${PROJECT_BINARY_DIR}/debian/conffiles"
    "${PROJECT_SOURCE_DIR}/cmake/debian/postinst"
    "${PROJECT_SOURCE_DIR}/cmake/debian/prerm"
    "${PROJECT_SOURCE_DIR}/cmake/debian/postrm")
# 0755 for the scripts and 0644 for conffiles, whatever the checkout's modes.
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

include(CPack)
