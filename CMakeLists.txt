cmake_minimum_required(VERSION 3.20)
project(cdpr VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(CDPR_WERROR "Treat warnings as errors" OFF)
option(CDPR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CDPR_BUILD_TESTS "Build the test suite" ON)
option(CDPR_BUILD_BENCH "Build the benchmarks" ON)
option(CDPR_FUZZ "Build the libFuzzer targets (clang only)" OFF)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS arkode cvode nvecserial sunlinsoldense sunmatrixdense)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)

set(CDPR_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wmissing-prototypes -Wvla
    -Wstrict-prototypes -Wdouble-promotion -Wno-unused-parameter -Wno-missing-field-initializers)
if(CDPR_WERROR)
  list(APPEND CDPR_WARNINGS -Werror)
endif()
# Determinism: no contraction of a*b+c into fma, no fast-math.
add_compile_options(-ffp-contract=off)
if(CDPR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# ---- the library: every .c under src/, one folder per concern ----
file(GLOB_RECURSE CDPR_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
add_library(cdpr ${CDPR_SOURCES})
add_library(cdpr::cdpr ALIAS cdpr)
target_include_directories(cdpr
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(cdpr PRIVATE ${CDPR_WARNINGS})
target_compile_definitions(cdpr PRIVATE CDPR_BUILDING CDPR_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(cdpr PROPERTIES C_VISIBILITY_PRESET hidden VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR} POSITION_INDEPENDENT_CODE ON)
# the commit the library is built from (cdpr_build_commit(), `cdpr --version`): captured from git at
# every build into generated/cdpr_commit.h, "unknown" outside a git checkout
set(CDPR_COMMIT_HEADER ${PROJECT_BINARY_DIR}/generated/cdpr_commit.h)
set(CDPR_COMMIT_CMD ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CDPR_COMMIT_HEADER}
  -P ${PROJECT_SOURCE_DIR}/cmake/git_commit.cmake)
execute_process(COMMAND ${CDPR_COMMIT_CMD})
add_custom_target(cdpr_commit COMMAND ${CDPR_COMMIT_CMD} BYPRODUCTS ${CDPR_COMMIT_HEADER} VERBATIM)
add_dependencies(cdpr cdpr_commit)
target_include_directories(cdpr PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(cdpr PRIVATE SUNDIALS::arkode SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense
  SUNDIALS::sunmatrixdense PkgConfig::YAML PUBLIC m)

# ---- the command-line tool ----
file(GLOB CDPR_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.c)
add_executable(cdpr_cli ${CDPR_CLI_SOURCES})
set_target_properties(cdpr_cli PROPERTIES OUTPUT_NAME cdpr)
target_include_directories(cdpr_cli PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/cli)
target_compile_options(cdpr_cli PRIVATE ${CDPR_WARNINGS})
target_compile_definitions(cdpr_cli PRIVATE CDPR_VERSION_STRING="${PROJECT_VERSION}"
  CDPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cdpr_cli PRIVATE cdpr)

if(CDPR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CDPR_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---- install: library, headers, pkg-config file, CMake package ----
include(CMakePackageConfigHelpers)
install(TARGETS cdpr cdpr_cli EXPORT cdprTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/cdpr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cdprTargets NAMESPACE cdpr:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdpr)
configure_package_config_file(cmake/cdprConfig.cmake.in ${PROJECT_BINARY_DIR}/cdprConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdpr)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cdprConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cdprConfig.cmake ${PROJECT_BINARY_DIR}/cdprConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdpr)
configure_file(cmake/cdpr.pc.in ${PROJECT_BINARY_DIR}/cdpr.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cdpr.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES examples/paper.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/cdpr/examples)

# ---- the paper's scenario, embedded in the library as a C string ----
set(CDPR_PAPER_YAML ${PROJECT_SOURCE_DIR}/examples/paper.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CDPR_PAPER_YAML})
file(READ ${CDPR_PAPER_YAML} CDPR_PAPER_HEX HEX)
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," CDPR_PAPER_BYTES "${CDPR_PAPER_HEX}")
file(WRITE ${PROJECT_BINARY_DIR}/generated/embedded_paper.c.tmp
  "/* generated by CMake from examples/paper.yaml: do not edit */\n"
  "extern const char cdpr_embedded_paper_yaml[];\n"
  "const char cdpr_embedded_paper_yaml[] = {${CDPR_PAPER_BYTES}0x00};\n")
configure_file(${PROJECT_BINARY_DIR}/generated/embedded_paper.c.tmp
  ${PROJECT_BINARY_DIR}/generated/embedded_paper.c COPYONLY)
target_sources(cdpr PRIVATE ${PROJECT_BINARY_DIR}/generated/embedded_paper.c)

# ---- libFuzzer targets (clang only; fuzz/CMakeLists.txt, docs/reliability.md) ----
if(CDPR_FUZZ)
  add_subdirectory(fuzz)
endif()
