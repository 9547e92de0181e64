# What `cmake --install build [--prefix P]` and the Debian package put on the robot besides the
# programs: the configuration, the systemd unit and the udev rule. The paths inside the unit
# are those of the prefix given at install time (not at configure time), so the script below
# runs at install time: CMAKE_INSTALL_PREFIX there is --prefix, or /usr inside `cpack`.
# The programs a robot owner runs: the controller, its monitor, the timing check, the robot
# model's checks, the board emulator, the calibration procedure, the campaigns (training a
# classifier), and the tools that open a recording (MCAP export, plots). Every install rule of
# a program is here.
# `cmake --build build --target installed-programs` builds just these, so packaging does not
# wait for the tests (installing does not depend on `all`: CMAKE_SKIP_INSTALL_ALL_DEPENDENCY).
add_custom_target(installed-programs)
foreach(program poised poise-monitor poise-timing poise-model poise-emu poise-campaign
                poise-calibrate poise-train poise-export poise-plot)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION bin)
    add_dependencies(installed-programs ${program})
  endif()
endforeach()

configure_file(install_deploy.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/install_deploy.cmake @ONLY)
install(SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/install_deploy.cmake)

# The Debian package: `cpack -G DEB` in the build folder (scripts/package.sh).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME poise)
set(CPACK_PACKAGE_VENDOR "poise")
set(CPACK_PACKAGE_CONTACT "poise maintainers <poise@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "balance controller for servo-driven humanoid robots (current-sensing push recovery)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# With CPACK_SET_DESTDIR the prefix cpack installs to is CPACK_INSTALL_PREFIX.
set(CPACK_INSTALL_PREFIX /usr)
# The install script writes absolute paths (/etc/poise); DESTDIR makes them land in the package.
set(CPACK_SET_DESTDIR ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
# Every shipped configuration file is a conffile: an owner's edits survive upgrades.
file(GLOB_RECURSE poise_config_files RELATIVE ${PROJECT_SOURCE_DIR}/config
  ${PROJECT_SOURCE_DIR}/config/*)
list(FILTER poise_config_files EXCLUDE REGEX "(^|/)\\.")
list(SORT poise_config_files)
list(TRANSFORM poise_config_files PREPEND /etc/poise/)
list(JOIN poise_config_files "\n" poise_conffiles)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/debian/conffiles "${poise_conffiles}\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_CURRENT_BINARY_DIR}/debian/conffiles
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
