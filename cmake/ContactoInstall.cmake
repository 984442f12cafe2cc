# `cmake --install build --prefix P`: headers, the per-layer static libraries, the CLI, the shipped
# data, examples and scripts, and the CMake package (find_package(contacto)):
#   P/include/contacto/...                         headers
#   P/lib/libcontacto_<layer>.a                    one library per layer
#   P/bin/contacto                                 the CLI
#   P/share/contacto/{data,examples,scripts}       robots, motions, scenarios, the figure scripts
#   P/lib/cmake/contacto/contactoConfig.cmake      targets contacto::contacto and contacto::<layer>
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CONTACTO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/contacto)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/contacto DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${CONTACTO_LAYER_TARGETS} contacto EXPORT contactoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT contactoTargets NAMESPACE contacto:: DESTINATION ${CONTACTO_INSTALL_CMAKEDIR})
if(TARGET contacto_cli)
  install(TARGETS contacto_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/examples
        DESTINATION ${CMAKE_INSTALL_DATADIR}/contacto
        PATTERN "CMakeLists.txt" EXCLUDE PATTERN "*.cpp" EXCLUDE PATTERN "sec2_two_link" EXCLUDE)
# The figure scripts import their shared helpers (plot_common.py) from their own folder.
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_forces.py ${PROJECT_SOURCE_DIR}/scripts/plot_trajectory.py
              ${PROJECT_SOURCE_DIR}/scripts/plot_common.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/contacto/scripts)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/contactoConfig.cmake.in
  ${PROJECT_BINARY_DIR}/contactoConfig.cmake INSTALL_DESTINATION ${CONTACTO_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/contactoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/contactoConfig.cmake ${PROJECT_BINARY_DIR}/contactoConfigVersion.cmake
        DESTINATION ${CONTACTO_INSTALL_CMAKEDIR})
