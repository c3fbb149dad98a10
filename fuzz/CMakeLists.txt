# libFuzzer targets (-DCDPR_FUZZ=ON, clang only). The library sources are compiled again into each
# target with the fuzzer's coverage instrumentation and AddressSanitizer + UBSan, so the code under
# test is instrumented, not only the harness. Typical use (docs/reliability.md):
#   CC=clang cmake -S . -B build-fuzz -DCDPR_FUZZ=ON -DCDPR_BUILD_TESTS=OFF -DCDPR_BUILD_BENCH=OFF
#   cmake --build build-fuzz --target fuzz_scenario
#   build-fuzz/fuzz/fuzz_scenario -max_total_time=60 -timeout=10 fuzz/corpus
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CDPR_FUZZ=ON needs clang (libFuzzer): configure a fresh build directory with CC=clang")
endif()

set(CDPR_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

add_executable(fuzz_scenario fuzz_scenario.c ${CDPR_SOURCES} ${PROJECT_BINARY_DIR}/generated/embedded_paper.c)
target_include_directories(fuzz_scenario PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
  ${PROJECT_BINARY_DIR}/generated)
add_dependencies(fuzz_scenario cdpr_commit)
target_compile_definitions(fuzz_scenario PRIVATE CDPR_BUILDING CDPR_VERSION_STRING="${PROJECT_VERSION}")
target_compile_options(fuzz_scenario PRIVATE ${CDPR_WARNINGS} ${CDPR_FUZZ_FLAGS})
target_link_options(fuzz_scenario PRIVATE ${CDPR_FUZZ_FLAGS})
target_link_libraries(fuzz_scenario PRIVATE SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial
  SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense PkgConfig::YAML m)
