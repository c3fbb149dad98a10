# Programs that embed the library, built and run by CTest (tests/CMakeLists.txt):
#   custom_controller  a controller block of its own in the simulation's loop (the whole library)
#   estimator_only     the estimator fed from a recorded run (cdpr-core alone: no SUNDIALS, no libyaml)
add_executable(custom_controller custom_controller.c)
target_compile_options(custom_controller PRIVATE ${CDPR_WARNINGS})
target_link_libraries(custom_controller PRIVATE cdpr)
add_executable(estimator_only estimator_only.c)
target_compile_options(estimator_only PRIVATE ${CDPR_WARNINGS})
target_link_libraries(estimator_only PRIVATE cdpr_core)
#   loop_response      the compensation loops' transfer, gain and phase margins, by sine injection (a block
#                      of its own after the built-in controller)
add_executable(loop_response loop_response.c)
target_compile_options(loop_response PRIVATE ${CDPR_WARNINGS})
target_link_libraries(loop_response PRIVATE cdpr m)
