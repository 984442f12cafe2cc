# cmake -DPREFIX=<dir> -DBUILD_DIR=<build> -P ContactoPackageInstall.cmake
# A fresh install for the package test: the prefix (inside the build tree, written only by this
# test) is emptied first so that a file removed from the project cannot linger in it.
if(NOT PREFIX MATCHES "/package-test/prefix$")
  message(FATAL_ERROR "refusing to empty ${PREFIX}: not the package test's prefix")
endif()
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX} RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD_DIR} --prefix ${PREFIX} failed (${rc})")
endif()
foreach(f include/contacto/io/scenario.hpp ${LIBDIR}/cmake/contacto/contactoConfig.cmake
          ${LIBDIR}/cmake/contacto/contactoConfigVersion.cmake bin/contacto share/contacto/data/robots/hrp2/hrp2.urdf
          share/contacto/examples/hrp2_double_support.yaml share/contacto/scripts/plot_forces.py
          share/contacto/scripts/plot_common.py)
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "not installed: ${PREFIX}/${f}")
  endif()
endforeach()
