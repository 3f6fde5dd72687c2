// Size probe: the same small image built three times (firmware/CMakeLists.txt)
//   ALLEY_RADIO_PROBE=0  baseline: clock, log, SPI
//   ALLEY_RADIO_PROBE=1  + the CC2420 driver, every call of its contract used
//   ALLEY_RADIO_PROBE=2  + the whole radio link (driver, framing, flooding, slot messages)
// tools/radio_bench.py prints the differences as the driver's flash and RAM.
#include "board.hpp"

#include "core/log.hpp"
#include "core/node_config.hpp"
#if ALLEY_RADIO_PROBE == 1
#include "drivers/cc2420.hpp"
#elif ALLEY_RADIO_PROBE == 2
#include "app/radio_link.hpp"
#endif

using B = board::Robot;

#if ALLEY_RADIO_PROBE == 1
static cc2420::Radio<B, 4, 40> radio;
#elif ALLEY_RADIO_PROBE == 2
static app::RadioLink<B> link;
#endif

int main() {
    B::LogUart::init();
    B::Clock::init();
    B::Spi::init();
    B::Irq::enable();
    core::Log<B::LogUart> log;
    uint8_t x = B::Spi::transfer(0x55);
#if ALLEY_RADIO_PROBE == 1
    const cc2420::Config cfg{26, 0xA11E, 1, {1, 2, 3, 4, 5, 6, 7, 8}, -77, 31};
    x = uint8_t(x + uint8_t(radio.init(cfg)));
    radio.on();
    uint8_t frame[20] = {0x41, 0x88};
    if (radio.prepare(frame, sizeof frame)) {
        cc2420::TxResult r = radio.transmit(B::Clock::now());
        while (r == cc2420::TxResult::Pending) r = radio.poll(B::Clock::now());
        x = uint8_t(x + uint8_t(r));
    }
    radio.service();
    cc2420::Radio<B, 4, 40>::Frame f;
    if (radio.read(f)) x = uint8_t(x + f.len);
    x = uint8_t(x + radio.channel_clear());
    radio.off();
#elif ALLEY_RADIO_PROBE == 2
    core::NodeConfig cfg = core::default_config(core::Role::Robot);
    link.boot(cfg);
    link.listen();
    link.comm_start(B::Clock::now(), 1, x & 1, 1000, 3000);
    link.probe(B::Clock::now());
    for (uint8_t i = 0; i < 10; ++i) {
        const app::SlotHeard h = link.on_radio_event(B::Clock::now());
        x = uint8_t(x + h.heard);
        link.on_timer(B::Clock::now());
        uint32_t t;
        x = uint8_t(x + link.next_wake(t));
    }
    link.report();
    link.comm_end();
#endif
    log << HAL_FLASH_STR("probe ") << x;
    log.end();
    for (;;) B::Power::idle();
}
