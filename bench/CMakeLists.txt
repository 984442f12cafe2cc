# One benchmark binary; each layer contributes a bench_<layer>.cpp.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(contacto_bench ${bench_sources})
target_link_libraries(contacto_bench PRIVATE contacto benchmark::benchmark_main)
target_compile_definitions(contacto_bench PRIVATE CONTACTO_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
