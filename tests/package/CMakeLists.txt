# A project of its own that uses the INSTALLED contacto (cmake/ContactoPackageTest.cmake configures
# it with CMAKE_PREFIX_PATH = the install prefix): find_package, link contacto::contacto, solve.
cmake_minimum_required(VERSION 3.25)
project(contacto_package_test LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(contacto 0.1 REQUIRED CONFIG)
add_executable(package_solve package_solve.cpp)
target_link_libraries(package_solve PRIVATE contacto::contacto)
# A per-layer target alone is enough for a program that only needs that layer.
add_executable(package_model package_model.cpp)
target_link_libraries(package_model PRIVATE contacto::model)
target_compile_definitions(package_model PRIVATE CONTACTO_INSTALLED_DATA_DIR="${contacto_DATA_DIR}")
