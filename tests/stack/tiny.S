; A tiny ATmega128 program whose worst-case stack is known by hand (tests/stack/stack_bound_test.py).
; avr-libc's start-up code sets SP to the top of RAM and calls main (2 B of return address).
;   main:  push r16                                 1 B   -> calls outer at 1 B
;   outer: push r28, push r29 + a 10-byte frame     12 B  -> calls leaf at 12 B
;   leaf:  rcall .+0 (2 B of room) + push r0        3 B
; from reset: 2 + 1 + 2 + 12 + 2 + 3 = 22 B.
; INT0: 2 B return address (hardware) + 3 pushes = 5 B; INT1: 2 + 4 pushes = 6 B.
; No handler re-enables interrupts: bound 22 + 6 = 28 B. Variants (-D):
;   NEST      INT0 executes sei: handlers nest, bound 22 + 5 + 6 = 33 B
;   RECURSE   leaf calls outer: recursion, no bound
;   ICALL     main also calls outer through a pointer read from RAM, with 2 B pushed:
;             unknown without a table entry; with one (main -> outer): 2 + 2 + 2 + 12 + 2 + 3 = 23 B
;   PUSHRET   leaf returns with a byte still pushed: a computed jump, an error
#include <avr/io.h>

        .section .bss
fptr:   .skip 2

        .text
        .global main
main:   push r16
        rcall outer
#ifdef ICALL
        push r17
        lds r30, fptr
        lds r31, fptr+1
        icall
        pop r17
#endif
        pop r16
        sei
1:      rjmp 1b

        .global outer
        .type outer, @function
outer:  push r28
        push r29
        in r28, _SFR_IO_ADDR(SPL)
        in r29, _SFR_IO_ADDR(SPH)
        sbiw r28, 10
        in r0, _SFR_IO_ADDR(SREG)
        cli
        out _SFR_IO_ADDR(SPH), r29
        out _SFR_IO_ADDR(SREG), r0
        out _SFR_IO_ADDR(SPL), r28
        rcall leaf
        adiw r28, 10
        in r0, _SFR_IO_ADDR(SREG)
        cli
        out _SFR_IO_ADDR(SPH), r29
        out _SFR_IO_ADDR(SREG), r0
        out _SFR_IO_ADDR(SPL), r28
        pop r29
        pop r28
        ret

        .global leaf
        .type leaf, @function
leaf:   rcall .+0
        push r0
#ifdef RECURSE
        rcall outer
#endif
        pop r0
        pop r0
#ifndef PUSHRET
        pop r0
#endif
        ret

        .global INT0_vect
INT0_vect:
        push r24
        in r24, _SFR_IO_ADDR(SREG)
        push r24
        push r25
#ifdef NEST
        sei
#endif
        pop r25
        pop r24
        out _SFR_IO_ADDR(SREG), r24
        pop r24
        reti

        .global INT1_vect
INT1_vect:
        push r24
        in r24, _SFR_IO_ADDR(SREG)
        push r24
        push r25
        push r26
        pop r26
        pop r25
        pop r24
        out _SFR_IO_ADDR(SREG), r24
        pop r24
        reti
