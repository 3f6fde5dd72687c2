// The robot image.
#include "board.hpp"

#include "app/node_app.hpp"
#include "app/stack_paint.hpp"

// Paints the free RAM before the C runtime sets up the stack (app/stack_paint.hpp). In
// assembly: in .init1 neither the stack pointer nor r1 = 0 can be relied on.
extern "C" void alley_paint_stack() __attribute__((naked, used, section(".init1")));
void alley_paint_stack() {
    __asm volatile(
        "    ldi r30, lo8(_end)\n"
        "    ldi r31, hi8(_end)\n"
        "    ldi r24, 0xC5\n"
        "    ldi r25, hi8(__stack)\n"
        "    rjmp 2f\n"
        "1:  st Z+, r24\n"
        "2:  cpi r30, lo8(__stack)\n"
        "    cpc r31, r25\n"
        "    brlo 1b\n"
        "    breq 1b\n" ::);
}

int main() {
    static app::NodeApp<board::Robot, app::RobotImage> node;
    node.boot();
    core::EventLoop<board::Robot>::run_forever(node);
}
