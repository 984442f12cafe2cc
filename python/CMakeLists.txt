# The Python package `contacto` (pybind11): build/python/contacto/{__init__.py, _contacto*.so},
# importable with PYTHONPATH=build/python under CONTACTO_PYTHON_EXECUTABLE (Debian's python3).
file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no -flto (a serial LTO link of the module on every rebuild; the bindings only call
# into the libraries, which are not LTO-built anyway).
pybind11_add_module(contacto_python MODULE NO_EXTRAS ${binding_sources})
set_target_properties(contacto_python PROPERTIES OUTPUT_NAME _contacto
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/contacto)
target_link_libraries(contacto_python PRIVATE contacto)
target_compile_options(contacto_python PRIVATE ${CONTACTO_WARNINGS})
target_compile_definitions(contacto_python PRIVATE CONTACTO_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
configure_file(contacto/__init__.py ${PROJECT_BINARY_DIR}/python/contacto/__init__.py COPYONLY)

if(CONTACTO_BUILD_TESTS)
  # pytest, as the unprivileged user when root (the tests write in their tmp_path and run the CLI).
  set(_env PYTHONPATH=${PROJECT_BINARY_DIR}/python CONTACTO_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples
           CONTACTO_DATA_DIR=${PROJECT_SOURCE_DIR}/data
           CONTACTO_PYTHON_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples/python MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1)
  if(TARGET contacto_cli)
    list(APPEND _env CONTACTO_CLI=$<TARGET_FILE:contacto_cli>)
  endif()
  file(GLOB test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${test_files})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
      COMMAND ${CMAKE_COMMAND} -E env ${_env}
              sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/unprivileged.sh
              ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
    set_tests_properties(python.${test_name} PROPERTIES LABELS python TIMEOUT 600)
  endforeach()
endif()
