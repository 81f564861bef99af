# What `cmake --install` puts on a board, and the Debian package (cpack -G DEB) made from it:
#   /usr/bin/pickline, /usr/bin/pickline-monitor        the firmware and the protocol monitor
#   /usr/bin/pickline-bench                              the stage and profile benchmarks
#   /etc/pickline/pickline.toml                          the board's configuration (a conffile)
#   /lib/systemd/system/pickline.service                 the service (Type=notify, watchdog)
#   /lib/udev/rules.d/60-pickline-camera.rules           stable camera device names
#   /usr/share/pickline/models/                          segmentation / detection models + cards
#   /usr/share/pickline/protocol/                        C99 header, encoder source and DBC
include(GNUInstallDirs)

foreach(program pickline pickline-monitor pickline-bench)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(FILES board/generic-aarch64/pickline.toml DESTINATION /etc/pickline OPTIONAL)
install(FILES board/systemd/pickline.service DESTINATION /lib/systemd/system)
install(FILES board/udev/60-pickline-camera.rules DESTINATION /lib/udev/rules.d)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pickline/models OPTIONAL)
install(FILES firmware/protocol/pickline_protocol.h firmware/protocol/pickline_protocol.c
              firmware/protocol/pickline.dbc
        DESTINATION ${CMAKE_INSTALL_DATADIR}/pickline/protocol)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pickline)
set(CPACK_PACKAGE_VENDOR "pickline")
set(CPACK_PACKAGE_CONTACT "pickline maintainers <pickline@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Perception firmware of a fruit-harvesting robot")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
endif()
# Runtime libraries of the firmware, by their Debian 12 package names (shlibdeps needs the
# target's dpkg database, which a cross build does not have).
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libopencv-core406, libopencv-imgproc406, libopencv-dnn406, libspng0, libgpiod2, libbenchmark1debian, libstdc++6 (>= 12)")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/board/debian/postinst ${PROJECT_SOURCE_DIR}/board/debian/prerm
    ${PROJECT_SOURCE_DIR}/board/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
