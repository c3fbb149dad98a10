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
  add_test(NAME ${name} COMMAND bash ${sh} $<TARGET_FILE:cdpr_cli> ${PROJECT_SOURCE_DIR})
endforeach()
# The programs of examples/embed, run with asserted results (their exit status).
add_test(NAME embed_custom_controller COMMAND custom_controller 60)
add_test(NAME embed_estimator_only COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/embed_estimator_only.sh
  $<TARGET_FILE:cdpr_cli> $<TARGET_FILE:estimator_only>)
