# One library target per architecture layer (see docs/architecture.md).
#
#   contacto_add_layer(<name> [DEPS <targets...>])
#
# Sources: src/<name>/*.cpp (none -> header-only INTERFACE library).
# Headers: include/contacto/<name>/*.hpp.
# Tests:   tests/<name>/*.cpp -> executable contacto_<name>_tests, registered with CTest.
# Globbing keeps each layer self-contained: adding a file needs no CMake edit.
function(contacto_add_layer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(target contacto_${name})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  set(includes $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${includes})
    target_link_libraries(${target} PUBLIC ${ARG_DEPS})
    target_compile_options(${target} PRIVATE ${CONTACTO_WARNINGS})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${includes})
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
  # Installed and exported as contacto::<name> (cmake/ContactoInstall.cmake), as the alias here.
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  set_property(GLOBAL APPEND PROPERTY CONTACTO_LAYER_TARGETS ${target})
  add_library(contacto::${name} ALIAS ${target})

  if(CONTACTO_BUILD_TESTS)
    file(GLOB_RECURSE tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/${name}/*.cpp)
    if(tests)
      add_executable(${target}_tests ${tests})
      target_link_libraries(${target}_tests PRIVATE ${target} contacto_testing GTest::gtest_main)
      target_compile_options(${target}_tests PRIVATE ${CONTACTO_WARNINGS})
      gtest_discover_tests(${target}_tests DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "CONTACTO_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
    endif()
  endif()
endfunction()
