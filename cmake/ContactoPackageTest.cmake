# CTest: `cmake --install` into a prefix inside the build tree, then tests/package/ (a separate
# project) configured against that prefix only, built and run; and the installed CLI.
set(_pkg ${PROJECT_BINARY_DIR}/package-test)
set(_launcher "")
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(_launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
add_test(NAME package.install
  COMMAND ${CMAKE_COMMAND} -DPREFIX=${_pkg}/prefix -DBUILD_DIR=${PROJECT_BINARY_DIR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/ContactoPackageInstall.cmake)
add_test(NAME package.configure
  COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/tests/package -B ${_pkg}/build
          -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${_pkg}/prefix
          -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${_launcher})
add_test(NAME package.build COMMAND ${CMAKE_COMMAND} --build ${_pkg}/build)
add_test(NAME package.solve
  COMMAND ${_pkg}/build/package_solve ${_pkg}/prefix/${CMAKE_INSTALL_DATADIR}/contacto/examples/hrp2_double_support.yaml)
add_test(NAME package.model COMMAND ${_pkg}/build/package_model)
add_test(NAME package.cli
  COMMAND ${_pkg}/prefix/${CMAKE_INSTALL_BINDIR}/contacto info ${_pkg}/prefix/${CMAKE_INSTALL_DATADIR}/contacto/data/robots/hrp2/hrp2.urdf)
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP contacto_installed)
set_tests_properties(package.configure PROPERTIES FIXTURES_REQUIRED contacto_installed FIXTURES_SETUP contacto_package_configured)
set_tests_properties(package.build PROPERTIES FIXTURES_REQUIRED "contacto_installed;contacto_package_configured"
                     FIXTURES_SETUP contacto_package_built)
set_tests_properties(package.solve package.model PROPERTIES FIXTURES_REQUIRED "contacto_installed;contacto_package_built")
set_tests_properties(package.cli PROPERTIES FIXTURES_REQUIRED contacto_installed PASS_REGULAR_EXPRESSION "HRP2|hrp2")
set_tests_properties(package.install package.configure package.build package.solve package.model package.cli
                     PROPERTIES LABELS package RUN_SERIAL FALSE)
