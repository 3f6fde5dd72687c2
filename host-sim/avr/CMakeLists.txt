# avr: a simavr ATmega128 running a firmware image (ELF or Intel HEX, checked before simavr reads it), with its parts (the CC2420 on its SPI and pins); may include timeline, radio, image, firmware.
add_library(alley_avr_node STATIC adc_on_demand.cpp avr_node.cpp cc2420_avr.cpp elf_check.cpp firmware.cpp log_text.cpp micaz_leds.cpp simavr_errors.cpp shared_flash.cpp
            timer0_async.cpp timer_hold.cpp watchdog_fix.cpp)
target_include_directories(alley_avr_node PUBLIC ${ALLEY_HOST_SIM_DIR})
target_link_libraries(alley_avr_node PUBLIC alley_timeline alley_radio alley_image PkgConfig::SIMAVR PkgConfig::LIBELF fmt::fmt)
