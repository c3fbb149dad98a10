file(GLOB CDPR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${CDPR_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # benchmarks use only the public headers, like any program built on the library
  target_compile_options(${name} PRIVATE ${CDPR_WARNINGS})
  target_compile_definitions(${name} PRIVATE CDPR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE cdpr m)
endforeach()
