/* Small functions whose -fstack-usage figures tests/stack/stack_bound_test.py checks against
   their disassembly and against stack_bound.py. */
volatile unsigned char sink;

/* a 10-byte frame: push r28, push r29, sbiw r28, 10 */
__attribute__((noinline)) unsigned char with_array(unsigned char i) {
    volatile unsigned char buf[10];
    buf[i & 7] = i;
    return buf[3];
}

/* no frame, call-saved registers pushed */
__attribute__((noinline)) long with_saved_regs(long x, long y) {
    return with_array(x) * y + with_array(y) + x / y;
}

int main(void) {
    for (;;) sink = with_saved_regs(sink, 3);
}
