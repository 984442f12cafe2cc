# libFuzzer harnesses, one per loader (docs/reliability.md). Configured with -DCONTACTO_FUZZ=ON and
# clang (the top-level CMakeLists.txt then compiles every layer with ASan + UBSan + fuzzer
# instrumentation). Each harness gets a CTest smoke run of a few seconds on the shipped files
# (fuzz/run_fuzzer.sh: a temporary corpus, the unprivileged user when root); long runs:
#   fuzz/run_fuzzer.sh build-fuzz/fuzz/fuzz_urdf 600 data/robots/*/*.urdf
set(CONTACTO_FUZZ_SMOKE_SECONDS 5 CACHE STRING "Seconds of each fuzzer's CTest smoke run")
set(src ${PROJECT_SOURCE_DIR})
set(contacto_fuzz_seeds_scenario_yaml ${src}/examples/hrp2_double_support.yaml ${src}/examples/hrp2_single_support.yaml
    ${src}/examples/hrp2_sway.yaml ${src}/examples/jvrc1_double_support.yaml ${src}/examples/hrp2_double_support_csv.yaml)
set(contacto_fuzz_seeds_contacts_yaml ${src}/data/robots/hrp2/contacts.yaml ${src}/data/robots/jvrc1/contacts.yaml)
set(contacto_fuzz_seeds_posture_yaml ${src}/data/robots/hrp2/halfsitting.yaml)
set(contacto_fuzz_seeds_urdf ${src}/data/robots/hrp2/hrp2.urdf ${src}/data/robots/jvrc1/jvrc1.urdf)
set(contacto_fuzz_seeds_motion_csv ${src}/data/motions/hrp2_lower_com.csv)
set(contacto_fuzz_seeds_check_output ${CMAKE_CURRENT_SOURCE_DIR}/seeds/check_output/report.json
    ${CMAKE_CURRENT_SOURCE_DIR}/seeds/check_output/solution.json)

add_custom_target(contacto_fuzzers)
foreach(name scenario_yaml contacts_yaml posture_yaml urdf motion_csv check_output)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE contacto_io)
  target_compile_definitions(fuzz_${name} PRIVATE CONTACTO_SOURCE_DATA_DIR="${src}/data")
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(contacto_fuzzers fuzz_${name})
  add_test(NAME fuzz_${name}_smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}> ${CONTACTO_FUZZ_SMOKE_SECONDS}
                   ${contacto_fuzz_seeds_${name}})
  set_tests_properties(fuzz_${name}_smoke PROPERTIES TIMEOUT 600 LABELS fuzz)
endforeach()
