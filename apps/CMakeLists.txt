# The contacto command line: one executable, one source file per sub-command (apps/cmd_*.cpp).
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(app_sources)
  add_executable(contacto_cli ${app_sources})
  set_target_properties(contacto_cli PROPERTIES OUTPUT_NAME contacto)
  target_link_libraries(contacto_cli PRIVATE contacto CLI11::CLI11)
  target_compile_definitions(contacto_cli PRIVATE CONTACTO_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_compile_options(contacto_cli PRIVATE ${CONTACTO_WARNINGS})
endif()

# The io layer's tests run the built CLI (bad input, exit codes, solve / check round trips).
if(TARGET contacto_cli AND TARGET contacto_io_tests)
  add_dependencies(contacto_io_tests contacto_cli)
  target_compile_definitions(contacto_io_tests PRIVATE CONTACTO_CLI_PATH="$<TARGET_FILE:contacto_cli>")
endif()
