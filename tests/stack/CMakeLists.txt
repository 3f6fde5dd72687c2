# tests/stack: the stack bound (tools/stack) on tiny programs whose stack is known by hand, on the firmware images, against the measured high-water mark; may include hal, firmware, host-sim and tools.
# tools/stack/stack_bound.py on tiny programs whose stack is known by hand (tiny.S, frames.c,
# built in the test with avr-gcc), on the real images, and against the measured high-water mark.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(case hand_computed_bound nesting_handlers_are_added recursion_is_an_error
             unknown_icall_is_an_error_and_the_table_resolves_it ret_with_bytes_pushed_is_an_error
             lowered_limit_fails_the_tool build_check_fails_with_a_lowered_limit
             su_figures_count_pushes_and_return_address bad_table_exits_2 usage_errors_exit_2
             robot_and_beacon_images bound_covers_the_measured_high_water_mark)
  add_test(NAME stack.${case}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/stack_bound_test.py ${CMAKE_BINARY_DIR}
                   StackBound.test_${case})
  set_tests_properties(stack.${case} PROPERTIES LABELS stack TIMEOUT 300)
endforeach()
