# Installing granlift: `cmake --install build --prefix P` puts
#   P/bin/granlift
#   P/${GRANLIFT_INSTALL_PYTHONDIR}/granlift_figures, granlift (the python
#     packages; the installed binary finds granlift_figures there)
#   P/share/granlift/{docs,examples,README.md}
#   P/include/granlift/<part>/*.hpp, P/lib/libgranlift_<part>.a and
#   P/lib/cmake/granlift (find_package(granlift): granlift::<part>)
# and CPack makes a Debian package of the same tree (cpack -G DEB in build/).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS granlift RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/granlift_figures
        DESTINATION ${GRANLIFT_INSTALL_PYTHONDIR}
        PATTERN __pycache__ EXCLUDE PATTERN "*.pyc" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs ${PROJECT_SOURCE_DIR}/examples
        DESTINATION ${CMAKE_INSTALL_DATADIR}/granlift)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/granlift)

# The engine libraries: every part but the command line.
set(GRANLIFT_EXPORTED_PARTS core stats theory contact neighbor integrate control io measure cell
    study report)
if(GRANLIFT_FLUID)
  list(APPEND GRANLIFT_EXPORTED_PARTS fluid)
endif()
set(GRANLIFT_EXPORTED_PARTS_NS "")
foreach(part ${GRANLIFT_EXPORTED_PARTS})
  set_target_properties(granlift_${part} PROPERTIES EXPORT_NAME ${part})
  list(APPEND GRANLIFT_EXPORTED_PARTS_NS granlift::${part})
  install(TARGETS granlift_${part} EXPORT granliftTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/granlift)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/${part}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/granlift FILES_MATCHING PATTERN "*.hpp")
endforeach()
string(REPLACE ";" " " GRANLIFT_EXPORTED_PARTS_NS "${GRANLIFT_EXPORTED_PARTS_NS}")
install(EXPORT granliftTargets NAMESPACE granlift::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granlift)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/granliftConfig.cmake.in
  ${PROJECT_BINARY_DIR}/granliftConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granlift)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/granliftConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/granliftConfig.cmake ${PROJECT_BINARY_DIR}/granliftConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/granlift)

# Debian package. A package runs on machines other than the build machine:
# configure it with -DGRANLIFT_NATIVE=OFF (the portable x86-64 baseline) and
# -DCMAKE_INSTALL_PREFIX=/usr, then `cpack -G DEB` in the build folder.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME granlift)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "DEM engine for the lift on an intruder in granular shear flow (He et al., JFM)")
set(CPACK_PACKAGE_CONTACT "granlift developers <granlift@localhost>")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy, python3-matplotlib")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-pandas")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
