# Firmware size budgets: the one place they are kept.
# The build fails when an image exceeds its budget (see cmake/check_size.cmake).
# Flash counts .text + .data (initialised data is stored in flash too);
# static RAM counts .data + .bss + .noinit (the stack is not included).
set(ALLEY_FLASH_BUDGET 49152)   # 48 KiB of the ATmega128's 128 KiB, the hard ceiling: fault recovery takes ~10 KiB, security (CCM* through the CC2420, counters, replay guard) ~6 KiB
set(ALLEY_RAM_BUDGET   2560)    # 2.5 KiB of its 4 KiB SRAM, the rest is stack (hard ceiling 3 KiB)
set(ALLEY_SRAM         4096)    # the ATmega128's SRAM: stack bound + static RAM must fit (tools/stack/check_stack.cmake)
