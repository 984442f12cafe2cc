cmake_minimum_required(VERSION 3.25)
project(contacto VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CONTACTO_BUILD_TESTS "Build the GoogleTest suites (CTest)" ON)
option(CONTACTO_BUILD_BENCHMARKS "Build the Google Benchmark target contacto_bench" OFF)
option(CONTACTO_BUILD_APPS "Build the contacto command-line tool" ON)
option(CONTACTO_NATIVE "Compile with -march=native (benchmarks on this machine only)" OFF)
option(CONTACTO_FUZZ "Build the libFuzzer harnesses (fuzz/; needs clang): every layer with ASan + UBSan" OFF)

set(CONTACTO_WARNINGS -Wall -Wextra -Wpedantic)

# Python bindings (python/): on by default when pybind11 is found (not in the sanitized fuzz build:
# an ASan extension does not load into python3), for Debian's python3 (the first python3 on PATH
# may be another one). The libraries are then position-independent (linked into the module).
set(CONTACTO_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the bindings and their tests")
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${CONTACTO_PYTHON_EXECUTABLE})
find_package(pybind11 2.6 CONFIG QUIET)
set(_contacto_python_default OFF)
if(pybind11_FOUND AND NOT CONTACTO_FUZZ)
  set(_contacto_python_default ON)
endif()
option(CONTACTO_BUILD_PYTHON "Build the Python bindings (pybind11)" ${_contacto_python_default})
if(CONTACTO_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "CONTACTO_BUILD_PYTHON=ON needs pybind11 (Debian: pybind11-dev python3-dev)")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
if(CONTACTO_NATIVE)
  add_compile_options(-march=native)
endif()
if(CONTACTO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CONTACTO_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(BLAS REQUIRED)  # the trajectory cost's rank-k updates (IPOPT and MUMPS use it too)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(CONTACTO_BUILD_APPS)
  find_package(CLI11 REQUIRED)
endif()

if(CONTACTO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # Shared test helpers (tests/testing/): data paths, finite differences, the allocation counter
  # (it interposes malloc: linked into test executables only).
  add_library(contacto_testing STATIC ${PROJECT_SOURCE_DIR}/tests/testing/allocation_counter.cpp)
  target_include_directories(contacto_testing PUBLIC ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(contacto_testing PUBLIC
    CONTACTO_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endif()

include(cmake/ContactoLayer.cmake)

# Layers, bottom to top; dependencies only point downwards (docs/architecture.md).
contacto_add_layer(core        DEPS Eigen3::Eigen)
contacto_add_layer(taylor      DEPS contacto_core)
contacto_add_layer(poly        DEPS contacto_taylor)
contacto_add_layer(constraints DEPS contacto_poly)
contacto_add_layer(spline      DEPS contacto_poly)
contacto_add_layer(model       DEPS contacto_taylor contacto_spline urdfdom::urdfdom_model yaml-cpp)
contacto_add_layer(motion      DEPS contacto_model contacto_spline)
contacto_add_layer(contact     DEPS contacto_model yaml-cpp)
contacto_add_layer(nlp         DEPS contacto_core PkgConfig::IPOPT)
contacto_add_layer(sip         DEPS contacto_constraints contacto_nlp)
contacto_add_layer(forces      DEPS contacto_contact contacto_sip contacto_motion)
contacto_add_layer(trajectory  DEPS contacto_model contacto_spline contacto_motion contacto_contact contacto_sip BLAS::BLAS)
contacto_add_layer(certify     DEPS contacto_forces contacto_trajectory)
contacto_add_layer(io          DEPS contacto_forces contacto_certify contacto_trajectory yaml-cpp nlohmann_json::nlohmann_json)
contacto_add_layer(study       DEPS contacto_io)
contacto_add_layer(viewer      DEPS contacto_io urdfdom::urdfdom_model)
# The viewer page's own HTML / CSS / JavaScript, compiled into the library (one self-contained file).
include(cmake/ContactoEmbed.cmake)
contacto_embed_assets(contacto_viewer
  viewer_html=${PROJECT_SOURCE_DIR}/src/viewer/assets/viewer.html
  viewer_css=${PROJECT_SOURCE_DIR}/src/viewer/assets/viewer.css
  viewer_js=${PROJECT_SOURCE_DIR}/src/viewer/assets/viewer.js)

add_library(contacto INTERFACE)
target_link_libraries(contacto INTERFACE contacto_io contacto_study contacto_viewer contacto_trajectory)
add_library(contacto::contacto ALIAS contacto)

if(CONTACTO_BUILD_APPS)
  add_subdirectory(apps)
endif()
# The trajectory problem's solve test checks its forces with the force layer's exact evaluator.
if(TARGET contacto_trajectory_tests)
  target_link_libraries(contacto_trajectory_tests PRIVATE contacto_forces)
endif()
# The motion tests also run the built `contacto motion` command (tests/motion/test_cli_motion.cpp).
if(TARGET contacto_cli AND TARGET contacto_motion_tests)
  add_dependencies(contacto_motion_tests contacto_cli)
  target_compile_definitions(contacto_motion_tests PRIVATE CONTACTO_CLI_PATH="$<TARGET_FILE:contacto_cli>")
endif()
option(CONTACTO_BUILD_EXAMPLES "Build the example programs (examples/)" ON)
if(CONTACTO_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
# tests/model/test_cli_info.cpp runs the built CLI.
if(CONTACTO_BUILD_TESTS AND TARGET contacto_cli AND TARGET contacto_model_tests)
  add_dependencies(contacto_model_tests contacto_cli)
  set_source_files_properties(tests/model/test_cli_info.cpp PROPERTIES
    COMPILE_DEFINITIONS "CONTACTO_CLI_PATH=\"$<TARGET_FILE:contacto_cli>\"")
endif()
# The viewer tests solve with the built CLI and run `contacto view`.
if(TARGET contacto_cli AND TARGET contacto_viewer_tests)
  add_dependencies(contacto_viewer_tests contacto_cli)
  target_compile_definitions(contacto_viewer_tests PRIVATE CONTACTO_CLI_PATH="$<TARGET_FILE:contacto_cli>")
endif()
# `contacto batch` (apps/cmd_batch.cpp) through the built CLI.
if(CONTACTO_BUILD_TESTS AND TARGET contacto_cli)
  add_executable(contacto_batch_tests tests/batch/test_batch.cpp)
  target_link_libraries(contacto_batch_tests PRIVATE contacto_core contacto_testing nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_options(contacto_batch_tests PRIVATE ${CONTACTO_WARNINGS})
  target_compile_definitions(contacto_batch_tests PRIVATE CONTACTO_CLI_PATH="$<TARGET_FILE:contacto_cli>")
  add_dependencies(contacto_batch_tests contacto_cli)
  gtest_discover_tests(contacto_batch_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "CONTACTO_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
# The viewer page in a real browser (tests/viewer/browser_test.py): Debian's headless Chromium,
# installed by scripts/install-deps.sh when CONTACTO_TEST_VIEWER=ON (as .ci/run does).
option(CONTACTO_TEST_VIEWER "Test the viewer page in headless Chromium (needs the chromium package)" OFF)
set(CONTACTO_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with numpy and PIL for the browser test (Debian's)")
if(CONTACTO_TEST_VIEWER AND CONTACTO_BUILD_TESTS AND TARGET contacto_cli)
  find_program(CONTACTO_CHROMIUM chromium REQUIRED)
  add_test(NAME viewer.browser
    COMMAND ${CONTACTO_TEST_PYTHON} ${PROJECT_SOURCE_DIR}/tests/viewer/browser_test.py
            --contacto $<TARGET_FILE:contacto_cli> --examples ${PROJECT_SOURCE_DIR}/examples --chromium ${CONTACTO_CHROMIUM})
  set_tests_properties(viewer.browser PROPERTIES TIMEOUT 300 LABELS viewer)
endif()

if(CONTACTO_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Install rules and the CMake package (find_package(contacto)); tests/package/ checks them.
get_property(CONTACTO_LAYER_TARGETS GLOBAL PROPERTY CONTACTO_LAYER_TARGETS)
include(cmake/ContactoInstall.cmake)
if(CONTACTO_BUILD_TESTS AND TARGET contacto_cli)
  include(cmake/ContactoPackageTest.cmake)
endif()

if(CONTACTO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(CONTACTO_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
