# hal: the HAL contract, its ATmega128 implementation (static inline register access, ISR glue) and its host implementation (a Device per node); includes nothing of the project.
# The host implementation of the HAL (the AVR one is header-only plus the ISR
# glue in src/avr/isr.cpp, compiled by the firmware build).
add_library(alley_hal_host STATIC src/host/device.cpp)
target_include_directories(alley_hal_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
