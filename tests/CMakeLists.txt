# Every tests/test_<name>.c is one cmocka program and one CTest test.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
file(GLOB CDPR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${CDPR_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${CDPR_WARNINGS})
  target_compile_definitions(${name} PRIVATE CDPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CDPR_CLI_PATH="$<TARGET_FILE:cdpr_cli>")
  target_link_libraries(${name} PRIVATE cdpr PkgConfig::CMOCKA m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endforeach()
# CLI tests are shell scripts: tests/cli_<name>.sh, run with the built binary.
file(GLOB CDPR_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
foreach(sh ${CDPR_CLI_TESTS})
  get_filename_component(name ${sh} NAME_WE)
  # the no-mutable-static-data check reads the objects' sections, where ASan puts its own globals' metadata
  if(CDPR_SANITIZE AND name STREQUAL "cli_sweep_globals")
    continue()
  endif()
  add_test(NAME ${name} COMMAND bash ${sh} $<TARGET_FILE:cdpr_cli> ${PROJECT_SOURCE_DIR})
endforeach()
# The programs of examples/embed, run with asserted results (their exit status).
add_test(NAME embed_custom_controller COMMAND custom_controller 60)
add_test(NAME embed_estimator_only COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/embed_estimator_only.sh
  $<TARGET_FILE:cdpr_cli> $<TARGET_FILE:estimator_only>)
add_test(NAME embed_loop_response COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/embed_loop_response.sh
  $<TARGET_FILE:cdpr_cli> $<TARGET_FILE:loop_response> ${PROJECT_SOURCE_DIR})
# The Python package's tests (python/tests, pytest) against this build's library and command; not under the
# sanitizers (an instrumented library cannot be loaded into an uninstrumented python3).
if(NOT CDPR_SANITIZE)
  add_test(NAME python COMMAND ${CDPR_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "CDPR_LIBRARY=$<TARGET_FILE:cdpr_io_shared>;CDPR_CLI=$<TARGET_FILE:cdpr_cli>;CDPR_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${PROJECT_SOURCE_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()
# Long runs (label `long`: `ctest -LE long` leaves them out): tests/long_<name>.sh, as the CLI tests.
file(GLOB CDPR_LONG_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/long_*.sh)
foreach(sh ${CDPR_LONG_TESTS})
  get_filename_component(name ${sh} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${sh} $<TARGET_FILE:cdpr_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES LABELS long TIMEOUT 1800)
endforeach()
