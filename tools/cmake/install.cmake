# `cmake --install BUILD --prefix P` lays out:
#   P/bin/learn2drive                           RUNPATH $ORIGIN/../lib (nothing from the build tree;
#                                               tools/cmake/runpath.cmake for absolute install dirs)
#   P/lib/libl2d_common.so, libl2d_controller.so, libl2d_bridge.so   shared, RUNPATH $ORIGIN,
#                                               SONAME lib*.so.MAJOR.MINOR (common/version.h.in)
#   P/include/learn2drive/{common,controller,bridge}/*.h   consumers include <learn2drive/controller/idm.h>
#                                               etc. (the targets' include directory is P/include; the
#                                               headers include each other relative to themselves)
#                                               (common/version.h generated: L2D_VERSION_*)
#   P/share/learn2drive/                        the shipped data (data/ of the source tree: lead_profiles/,
#                                               idm_params/, models/, ...), plot/ (tools/plot/*.py) and
#                                               python/traci_platoon.py (the TraCI driver, tests/python/)
#   P/share/doc/learn2drive/README.md, sweep/README.md   this README and tools/sweep/README.md
#   P/lib/cmake/Learn2Drive/                    find_package(Learn2Drive): Learn2Drive::common,
#                                               Learn2Drive::controller, Learn2Drive::bridge, one
#                                               export file each (Learn2Drive<Component>Targets.cmake),
#                                               so that a component asked for defines only its own
#                                               targets and those it needs; with bridge also the
#                                               executable Learn2Drive::learn2drive and
#                                               learn2drive_add_test (Learn2DriveTesting.cmake)
#   P/lib/pkgconfig/learn2drive{,-controller,-common}.pc   pkg-config: the same three components
#                                               (learn2drive = bridge), prefix found from the file's
#                                               own place (${pcfiledir}), so relocatable too
#   P/<L2D_PYTHON_INSTALL_DIR>/learn2drive*.so  the Python module (python/), when it is built, and
#                                               its type stubs learn2drive.pyi
# The installed binaries find P/share/learn2drive relative to themselves (common/data_path.h).
include(CMakePackageConfigHelpers)

set(L2D_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Learn2Drive)

# Before 1.0 a minor version may break the ABI, so the SONAME carries MAJOR.MINOR (as the
# package's SameMinorVersion compatibility below): a program linked against 0.1 will not load 0.2.
foreach(component common controller bridge)
  set_target_properties(l2d_${component} PROPERTIES EXPORT_NAME ${component} INSTALL_RPATH "$ORIGIN"
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  # The include directory comes with each target's INSTALL_INTERFACE (no INCLUDES DESTINATION: twice).
  install(TARGETS l2d_${component} EXPORT Learn2Drive_${component}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT Learn2Drive_${component} NAMESPACE Learn2Drive:: DESTINATION ${L2D_INSTALL_CMAKEDIR}
          FILE Learn2Drive_${component}Targets.cmake)
endforeach()
l2d_install_runpath(L2D_BIN_RUNPATH ${CMAKE_INSTALL_BINDIR})
set_target_properties(learn2drive PROPERTIES INSTALL_RPATH "${L2D_BIN_RUNPATH}")
# The binary is exported too (Learn2Drive::learn2drive, loaded with the bridge component), for
# learn2drive_add_test (tools/cmake/Learn2DriveTesting.cmake): a user's headless runs under ctest.
install(TARGETS learn2drive EXPORT Learn2Drive_tools RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT Learn2Drive_tools NAMESPACE Learn2Drive:: DESTINATION ${L2D_INSTALL_CMAKEDIR}
        FILE Learn2Drive_toolsTargets.cmake)
install(FILES ${PROJECT_SOURCE_DIR}/tools/cmake/Learn2DriveTesting.cmake DESTINATION ${L2D_INSTALL_CMAKEDIR})

# Public headers, in the source tree's layout below learn2drive/: <learn2drive/controller/idm.h>.
foreach(dir common controller bridge)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/learn2drive/${dir}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/include/common/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/learn2drive/common)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/learn2drive)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/plot/ DESTINATION ${CMAKE_INSTALL_DATADIR}/learn2drive/plot
        FILES_MATCHING PATTERN "*.py")
# The documentation the programs' help names: README.md and tools/sweep/README.md (sweep --help).
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/learn2drive)
install(FILES ${PROJECT_SOURCE_DIR}/tools/sweep/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/learn2drive/sweep)
# The complete TraCI driver of README's Python section (also the ctest python.traci_platoon_matches_bridge).
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tests/python/traci_platoon_test.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/learn2drive/python RENAME traci_platoon.py)

configure_package_config_file(${PROJECT_SOURCE_DIR}/tools/cmake/Learn2DriveConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/Learn2DriveConfig.cmake
                              INSTALL_DESTINATION ${L2D_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/Learn2DriveConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/Learn2DriveConfig.cmake ${PROJECT_BINARY_DIR}/Learn2DriveConfigVersion.cmake
        DESTINATION ${L2D_INSTALL_CMAKEDIR})

# pkg-config files for builds without CMake (tools/cmake/pkgconfig/*.pc.in). With the usual relative
# install directories the prefix is found from the .pc file's own place (${pcfiledir}), so a moved
# prefix works; an absolute one (-DCMAKE_INSTALL_LIBDIR=/opt/l2d/lib64, as some distributions pass)
# is written as given, and the prefix is the configured one.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  set(L2D_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(L2D_PC_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(L2D_PC_INCLUDEDIR "${CMAKE_INSTALL_FULL_INCLUDEDIR}")
  set(L2D_PC_DATADIR "${CMAKE_INSTALL_FULL_DATADIR}")
  set(L2D_PC_PKGDIR "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig")
else()
  file(RELATIVE_PATH L2D_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  string(REGEX REPLACE "/$" "" L2D_PC_TO_PREFIX "${L2D_PC_TO_PREFIX}")
  set(L2D_PC_PREFIX "\${pcfiledir}/${L2D_PC_TO_PREFIX}")
  set(L2D_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(L2D_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  set(L2D_PC_DATADIR "\${prefix}/${CMAKE_INSTALL_DATADIR}")
  set(L2D_PC_PKGDIR "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
endif()
list(TRANSFORM L2D_EIGEN_ALIGNMENT PREPEND "-D" OUTPUT_VARIABLE L2D_PC_EIGEN_CFLAGS)
list(JOIN L2D_PC_EIGEN_CFLAGS " " L2D_PC_EIGEN_CFLAGS)
foreach(pc learn2drive-common learn2drive-controller learn2drive)
  configure_file(${PROJECT_SOURCE_DIR}/tools/cmake/pkgconfig/${pc}.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/${pc}.pc DESTINATION ${L2D_PC_PKGDIR})
endforeach()
