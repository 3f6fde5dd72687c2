#include "avr/avr_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>

#include "avr/adc_on_demand.hpp"
#include "avr/micaz_leds.hpp"
#include "avr/shared_flash.hpp"
#include "avr/simavr_errors.hpp"
#include "avr/simavr_io.hpp"
#include "avr/timer0_async.hpp"
#include "avr/timer_hold.hpp"
#include "avr/watchdog_fix.hpp"

extern "C" {
#include <avr_adc.h>
#include <avr_eeprom.h>
#include <avr_extint.h>
#include <avr_ioport.h>
#include <avr_timer.h>
#include <avr_uart.h>
#include <avr_watchdog.h>
#include <sim_avr.h>
#include <sim_core.h>
#include <sim_elf.h>
#include <sim_interrupts.h>
#include <sim_io.h>
}

namespace sim {

namespace {
// ATmega128 data-space addresses the workarounds need.
constexpr uint16_t kSpcr = 0x2D, kSpsr = 0x2E, kSpdr = 0x2F;
constexpr uint16_t kTimsk = 0x57, kEtimsk = 0x7D, kTccr1b = 0x4E;

// The quantum's end. It stays armed (one cycle on) until run_until cancels it:
// when it fires in the same avr_run() as a SLEEP, a one-shot timer would be
// gone before simavr computes the sleep, and the node would jump to its next
// timer, far past the quantum (seen as radio frames delivered 0.4 s late).
avr_cycle_count_t stop_timer(avr_t*, avr_cycle_count_t when, void*) { return when + 1; }

// simavr's avr_run_one runs on to the next instruction itself while the CPU runs, no
// interrupt is due (interrupt_state 0) and run_cycle_count says no cycle timer falls due
// after it; every cycle timer registered or cancelled recomputes run_cycle_count, capped
// at run_cycle_limit. simavr 1.6 leaves that cap at 1 (one instruction a call, set again
// at every reset); the stepping loop raises it for its own run: between instructions it
// would only find no timer due and no interrupt to serve, so the instructions, their
// cycles and every event stay the same, with one call per stretch instead of one per
// instruction. The gdb path keeps 1 (a breakpoint is checked per call).
constexpr avr_cycle_count_t kRunOnCycles = avr_cycle_count_t(1) << 40;

// One step of simavr 1.6's avr_callback_run_raw (sim_avr.c), the same operations
// in the same order, without the two calls per instruction and with the cycle
// timer pass left out while the CPU runs and no timer is due (the pass would
// only compute the sleep time and run_cycle_count, done here the same way).
// An awake robot spends most of the simulator's time in this loop.
// `started` is set to the PC of the last instruction started (a crash's own).
// Returns the cycles the CPU slept in this step (the jump of a SLEEP).
inline avr_cycle_count_t run_one_step(avr_t* avr, avr_flashaddr_t& started) {
    avr_flashaddr_t new_pc = avr->pc;
    if (avr->state == cpu_Running) new_pc = avr_run_one(avr);   // leaves avr->pc at the last one it ran
    started = avr->pc;
    avr_cycle_count_t sleep;
    const avr_cycle_timer_slot_t* head = avr->cycle_timers.timer;
    if (avr->state == cpu_Running && head && head->when > avr->cycle) {
        sleep = head->when - avr->cycle;
        avr_cycle_count_t run = sleep <= avr->run_cycle_limit ? sleep : avr->run_cycle_limit;
        avr->run_cycle_count = run ? run : 1;
    } else {
        sleep = avr_cycle_timer_process(avr);
    }
    avr->pc = new_pc;
    if (avr->state == cpu_Sleeping) {
        if (!avr->sreg[S_I]) {
            avr->state = cpu_Done;
            return 0;
        }
        avr->sleep(avr, sleep);
        avr->cycle += 1 + sleep;
        if (avr->interrupt_state) avr_service_interrupts(avr);
        return 1 + sleep;
    }
    if (avr->state == cpu_Running && avr->interrupt_state) avr_service_interrupts(avr);
    return 0;
}
constexpr size_t kDataSpaceBytes = 0x10000;   // every address an AVR data access can form
}  // namespace

AvrNode::AvrNode(int index, std::shared_ptr<const Firmware> fw, uint64_t boot_cycle, uint8_t reset_flags)
    : index_(index), fw_(std::move(fw)), boot_cycle_(boot_cycle), clock_(boot_cycle), log_expander_(fw_->log_text) {
    avr_ = avr_make_mcu_by_name(fw_->mmcu.c_str());
    if (!avr_) throw SimError("simavr does not know the " + fw_->mmcu);
    avr_init(avr_);
    avr_->log = LOG_ERROR;
    // Workaround: simavr 1.6 logs a load or store past RAMEND, crashes the core, and then does
    // the access anyway, on the heap past its data array. The array spans the whole 64 KiB
    // data space instead (still simavr's malloc, freed by avr_terminate), so a stray access of
    // a foreign image stays inside it.
    if (auto* data = static_cast<uint8_t*>(std::realloc(avr_->data, kDataSpaceBytes))) {
        std::memset(data + avr_->ramend + 1, 0, kDataSpaceBytes - (avr_->ramend + 1));
        avr_->data = data;
    } else {
        throw std::bad_alloc();
    }
    // simavr loads .mmcu settings from the ELF (frequency, voltages), flash and .eeprom.
    avr_load_firmware(avr_, static_cast<elf_firmware_t*>(fw_->elf.get()));
    shared_flash_ = std::make_unique<SharedFlash>(avr_);   // one copy of the same program for every node
    if (!avr_->aref) avr_->aref = fw_->vcc ? fw_->vcc : 3300;  // unset AREF would read as 3.3 V silently

    // Workaround: the default sleep callback usleep()s to keep pace with the
    // wall clock; a SLEEP must instead jump straight to the next event.
    avr_->sleep = reinterpret_cast<void (*)(avr_t*, avr_cycle_count_t)>(&AvrNode::sleep_hook);

    // Workaround: the UART echoes to stdout and usleep()s on every RX poll by default.
    for (char port : {'0', '1'}) {
        uint32_t flags = 0;
        avr_ioctl(avr_, AVR_IOCTL_UART_GET_FLAGS(port), &flags);
        flags &= ~(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
        avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS(port), &flags);
    }
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                            &AvrNode::uart_out_hook, this);

    // Workaround: with ISC at its reset (low-level) value a held-low pin makes
    // simavr fire INTn on every cycle even after the firmware picks edges.
    for (uint8_t n = 0; n < 8; ++n) avr_extint_set_strict_lvl_trig(avr_, n, 0);

    // Workaround: simavr 1.6 completes every SPI byte 100 us after the SPDR
    // write; re-time it to 8 SCK periods as on the chip (16 cycles at fosc/2).
    spi_module_ = find_io_module(avr_, "spi");
    for (avr_io_t* io = avr_->io_port; io; io = io->next)
        if (io->kind && std::strcmp(io->kind, "timer") == 0 && reinterpret_cast<avr_timer_t*>(io)->name == '1') timer1_ = io;
    if (spi_module_)
        avr_register_io_write(avr_, kSpdr, reinterpret_cast<avr_io_write_t>(&AvrNode::spdr_write_hook), this);

    // simavr leaves MCUCSR clear after avr_init; the chip sets PORF on power-on. WDTON is bit 0
    // of the extended fuse byte (doc2467, "Fuse Bits"); an image without fuses leaves it unprogrammed.
    const auto* elf = static_cast<const elf_firmware_t*>(fw_->elf.get());
    const uint8_t efuse = (elf && elf->fuse && elf->fusesize >= 3) ? elf->fuse[2] : 0xFF;
    watchdog_fix_ = std::make_unique<WatchdogFix>(avr_, efuse, reset_flags);
    timer_hold_ = std::make_unique<TimerHold>(avr_);   // first: it keeps simavr's own TCNTn writes
    timer0_async_ = std::make_unique<Timer0Async>(avr_);
    leds_ = std::make_unique<MicazLeds>(*this);
}

AvrNode::~AvrNode() {
    if (!avr_) return;
    leds_.reset();
    // avr_terminate empties the module list
    auto* watchdog = reinterpret_cast<avr_watchdog_t*>(find_io_module(avr_, "watchdog"));
    shared_flash_.reset();   // the node's own flash array, which avr_terminate frees
    avr_terminate(avr_);   // the modules' own IRQs, gdb, VCD, flash and data memory
    // What simavr 1.6's avr_terminate leaves allocated (LeakSanitizer, ./alley test --sanitize):
    // the IRQs of I/O registers made on demand (avr_iomem_getirq) and the hooks on them, the
    // names of every interrupt vector's IRQs and of the interrupt table's, the hook the
    // watchdog's reset puts on its vector (the ATmega128 has no watchdog interrupt, so that
    // vector is in no table), and the IRQ pool. avr_free_irq frees names and hooks, and the
    // IRQs themselves only where it allocated them.
    for (auto& io : avr_->io)
        if (io.irq) avr_free_irq(io.irq, 9);   // 8 pins and the whole register
    for (int i = 0; i < avr_->interrupts.vector_count; ++i)
        if (avr_->interrupts.vector[i]) avr_free_irq(avr_->interrupts.vector[i]->irq, AVR_INT_IRQ_COUNT);
    avr_free_irq(avr_->interrupts.irq, AVR_INT_IRQ_COUNT);
    if (watchdog && watchdog->watchdog.vector == 0) avr_free_irq(watchdog->watchdog.irq, AVR_INT_IRQ_COUNT);
    std::free(avr_->irq_pool.irq);
    std::free(avr_);
}

uint64_t AvrNode::global_cycle() const { return powered_ ? clock_.global(avr_->cycle) : off_global_; }

void AvrNode::own_flash() { shared_flash_->unshare(); }

// simavr's reset (registers, I/O modules, timers; the EEPROM stays), MCUCSR as the chip leaves
// it, the pins the world drives driven again, the clock anchored at the node's time now.
void AvrNode::restart(uint8_t mcucsr_flags) {
    const uint64_t now = global_cycle();
    avr_reset(avr_);
    watchdog_fix_->after_reset(mcucsr_flags);
    for (int i = 0; i < 7; ++i) {
        if (!external_mask_[i]) continue;
        avr_ioport_external_t ext;
        ext.name = uint8_t('A' + i);
        ext.mask = external_mask_[i];
        ext.value = external_value_[i];
        avr_ioctl(avr_, AVR_IOCTL_IOPORT_SET_EXTERNAL('A' + i), &ext);
        // The reset cleared the PIN register: without the levels put back a driven pin reads
        // low (a bumper pressed) until the world next changes it.
        for (avr_io_t* io = avr_->io_port; io; io = io->next) {
            auto* p = reinterpret_cast<avr_ioport_t*>(io);
            if (!io->kind || std::strcmp(io->kind, "port") != 0 || p->name != 'A' + i) continue;
            avr_->data[p->r_pin] = uint8_t((avr_->data[p->r_pin] & ~external_mask_[i]) | external_value_[i]);
        }
    }
    clock_.anchor(now, avr_->cycle, clock_.rate());
    ran_last_ = true;
    timer1_may_run_ = true;
    outputs_changed();   // the registers are at their reset values
    state_ = State::Running;
    stop_reason_.clear();
    last_error_.clear();
    // What was typed into the console before now is lost.
    while (!uart_input_.empty() && uart_input_.front().first < now) uart_input_.pop_front();
}

bool AvrNode::powered() const { return powered_; }

uint64_t AvrNode::local_cycle(uint64_t global) const { return clock_.local(global); }

void AvrNode::reset(uint8_t mcucsr_flags) {
    if (powered_ && global_cycle() > boot_cycle_) restart(mcucsr_flags);
}

void AvrNode::set_powered(bool on, uint8_t mcucsr_flags) {
    if (on == powered_) return;
    if (!on) {
        off_global_ = global_cycle();
        leds_->power_off(off_global_);
        powered_ = false;
        outputs_changed();   // the H-bridge unpowered
        return;
    }
    powered_ = true;
    clock_.anchor(off_global_, avr_->cycle, clock_.rate());   // global_cycle() is off_global_ now
    restart(mcucsr_flags);
}

void AvrNode::set_clock_ppm(double ppm) {
    if (powered_) clock_.anchor(global_cycle(), avr_->cycle, 1.0 + ppm * 1e-6);
    else clock_.anchor(off_global_, avr_->cycle, 1.0 + ppm * 1e-6);
}

void AvrNode::sleep_hook(avr_t*, uint64_t) {}

bool AvrNode::flag_outputs(uint64_t* word, uint64_t bit) {
    outputs_word_ = word;
    outputs_bit_ = bit;
    outputs_changed();
    return true;
}

void AvrNode::outputs_changed() {
    if (outputs_word_) *outputs_word_ |= outputs_bit_;
}

void AvrNode::spdr_write_hook(avr_t* avr, uint16_t, uint8_t, void* param) {
    auto* self = static_cast<AvrNode*>(param);
    // Our hook runs after the SPI module's own write handler, which has just
    // registered its completion timer: find that timer and move it.
    for (avr_cycle_timer_slot_t* t = avr->cycle_timers.timer; t; t = t->next) {
        if (t->param != self->spi_module_) continue;
        static const uint8_t kDiv[4] = {4, 16, 64, 128};
        const uint8_t spcr = avr->data[kSpcr], spsr = avr->data[kSpsr];
        unsigned div = kDiv[spcr & 3];
        if (spsr & 1) div /= 2;  // SPI2X
        avr_cycle_timer_register(avr, 8 * div, t->timer, t->param);
        break;
    }
}

void AvrNode::uart_out_hook(avr_irq_t*, uint32_t value, void* param) {
    auto* self = static_cast<AvrNode*>(param);
    if (!self->on_uart_byte) return;
    self->log_expander_.feed(uint8_t(value), self->global_cycle(),
                             [self](uint8_t b, uint64_t at) { self->on_uart_byte(b, at); });
}

void AvrNode::write_eeprom(uint16_t addr, const std::vector<uint8_t>& bytes) {
    avr_eeprom_desc_t d;
    d.ee = const_cast<uint8_t*>(bytes.data());
    d.offset = addr;
    d.size = uint32_t(bytes.size());
    avr_ioctl(avr_, AVR_IOCTL_EEPROM_SET, &d);  // returns -1 even on success (simavr 1.6)
}

std::vector<uint8_t> AvrNode::read_eeprom(uint16_t addr, uint16_t n) const {
    avr_eeprom_desc_t d;
    d.ee = nullptr;
    d.offset = addr;
    d.size = n;
    avr_ioctl(avr_, AVR_IOCTL_EEPROM_GET, &d);
    if (!d.ee) return std::vector<uint8_t>(n, 0xFF);
    return std::vector<uint8_t>(d.ee, d.ee + n);
}

void AvrNode::drive_pin(char port, uint8_t bit, bool level) {
    if (port < 'A' || port > 'G' || bit > 7) throw SimError(fmt::format("no pin P{}{} on the atmega128", port, bit));
    const int i = port - 'A';
    const uint8_t m = uint8_t(1u << bit);
    external_mask_[i] |= m;
    external_value_[i] = level ? uint8_t(external_value_[i] | m) : uint8_t(external_value_[i] & ~m);
    avr_ioport_external_t ext;
    ext.name = uint8_t(port);
    ext.mask = external_mask_[i];
    ext.value = external_value_[i];
    avr_ioctl(avr_, AVR_IOCTL_IOPORT_SET_EXTERNAL(port), &ext);
    avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ(port), bit), level ? 1 : 0);
}

void AvrNode::inject_uart(uint64_t at, const std::string& bytes) {
    // Kept in time order: delivery takes from the front, so an input given out
    // of order would hold back every earlier one behind it.
    auto pos = std::upper_bound(uart_input_.begin(), uart_input_.end(), at,
                                [](uint64_t t, const std::pair<uint64_t, std::string>& e) { return t < e.first; });
    uart_input_.emplace(pos, at, bytes);
}

void AvrNode::deliver_uart_input() {
    if (uart_input_.empty() || uart_input_.front().first > global_cycle()) return;   // every quantum: keep it cheap
    avr_irq_t* in = avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    while (!uart_input_.empty() && uart_input_.front().first <= global_cycle()) {
        for (char c : uart_input_.front().second) avr_raise_irq(in, uint8_t(c));
        uart_input_.pop_front();
    }
}

// Timer1 drives only the motor PWM on the robot, and host-sim reads the duty from the
// compare registers (motor_outputs): its waveform is three simavr events per 278 us
// period while a robot drives, each a pass through the step loop, and they keep a
// sleeping robot from skipping the quantum. Unless the waveform is asked for, the
// module's cycle timers are dropped at each quantum: the firmware sees the same
// registers, only TCNT1 and the Timer1 flags in TIFR stand still. Not while a
// Timer1 interrupt is enabled (TIMSK TICIE1/OCIE1A/OCIE1B/TOIE1, ETIMSK OCIE1C).
// Only the firmware's writes (or a reset) start Timer1's events again: after a quantum the
// node slept through without running, there is nothing new to drop.
void AvrNode::drop_timer1_events() {
    if (!timer1_may_run_) return;
    timer1_may_run_ = false;
    if (!timer1_ || timer1_waveform_ || !(avr_->data[kTccr1b] & 0x07)) return;   // CS1: stopped, no events
    if ((avr_->data[kTimsk] & 0x3C) || (avr_->data[kEtimsk] & 0x01)) return;
    for (avr_cycle_timer_slot_t* t = avr_->cycle_timers.timer; t;) {
        avr_cycle_timer_slot_t* next = t->next;
        if (t->param == timer1_) avr_cycle_timer_cancel(avr_, t->timer, t->param);
        t = next;
    }
}

void AvrNode::run_until(uint64_t target_global) {
    ran_last_ = false;
    if (!powered_) {
        off_global_ = std::max(off_global_, target_global);
        return;
    }
    if (state_ != State::Running || target_global <= boot_cycle_) return;
    const avr_cycle_count_t target = clock_.local(target_global);
    if (avr_->cycle >= target) return;
    if (!uart_input_.empty()) deliver_uart_input();   // (both tested here: every node, every quantum)
    if (timer1_may_run_) drop_timer1_events();
    // Fast path: a sleeping CPU with no interrupt pending whose next timer lies
    // beyond the quantum has nothing to do in it; move its clock on as simavr's
    // own sleep would (its timer list is sorted by due cycle).
    if (avr_->state == cpu_Sleeping && !avr_has_pending_interrupts(avr_)) {
        const avr_cycle_timer_slot_t* next = avr_->cycle_timers.timer;
        if (!next || next->when > target) {
            sleep_cycles_ += target - avr_->cycle;
            avr_->cycle = target;
            return;
        }
    }
    ran_last_ = true;
    timer1_may_run_ = true;
    outputs_changed();
    // A cycle timer at the quantum's end caps how far a SLEEP may jump.
    avr_cycle_timer_register(avr_, target - avr_->cycle, stop_timer, this);
    const SimavrErrors errors(avr_, last_error_);
    avr_flashaddr_t pc = avr_->pc;   // of the instruction last started (a crash's own)
    if (avr_->run == avr_callback_run_raw) {   // not under gdb (avr_callback_run_gdb)
        avr_t* const avr = avr_;
        const avr_cycle_count_t limit = run_on_ ? kRunOnCycles : 1;
        avr->run_cycle_limit = limit;
        while (avr->cycle < target) {
            sleep_cycles_ += run_one_step(avr, pc);
            ++steps_;
            if (avr->state == cpu_Done || avr->state == cpu_Crashed) break;
            // A watchdog timeout swaps in simavr's reset as avr->run: do it now, not a quantum late.
            if (avr->run != avr_callback_run_raw) {
                avr->run(avr);
                avr->run_cycle_limit = limit;   // the reset put it back to 1
            }
        }
        avr->run_cycle_limit = 1;   // as simavr has it, for anything run outside this loop
    } else {
        while (avr_->cycle < target) {
            const avr_cycle_count_t before = avr_->cycle;
            const bool was_sleeping = avr_->state == cpu_Sleeping;
            pc = avr_->pc;
            avr_run(avr_);
            if (was_sleeping) sleep_cycles_ += avr_->cycle - before;
            if (avr_->state == cpu_Done || avr_->state == cpu_Crashed) break;
        }
    }
    if (avr_->state == cpu_Done) {
        state_ = State::Stopped;
        stop_reason_ = "stopped (sleep with interrupts off)";
    } else if (avr_->state == cpu_Crashed) {
        state_ = State::Crashed;
        stop_reason_ = crash_reason(pc);
    }
    avr_cycle_timer_cancel(avr_, stop_timer, this);
    if (avr_->cycle > target) max_overshoot_ = std::max<uint64_t>(max_overshoot_, avr_->cycle - target);
}

// The core stopped at `pc`: simavr's own line for it when it logged one.
std::string AvrNode::crash_reason(uint32_t pc) const {
    std::string why = last_error_;
    if (why.empty() && (pc + 2 > avr_->flashend || avr_->pc > avr_->flashend))
        why = fmt::format("ran past the end of the flash (0x{:05x})", avr_->flashend);
    return fmt::format("crashed at pc=0x{:05x}{}{}", pc, why.empty() ? "" : ": ", why);
}

// ATmega128 data-space addresses (iom128.h + 0x20) of the motor outputs.
namespace {
constexpr uint16_t kTccr1a = 0x4F, kOcr1al = 0x4A, kOcr1bl = 0x48, kPortc = 0x35, kDdrc = 0x34;
constexpr uint8_t kCom1a1 = 1u << 7, kCom1b1 = 1u << 5;
}  // namespace

Node::MotorOutputs AvrNode::motor_outputs() const {
    const uint8_t* d = avr_->data;
    MotorOutputs m;
    if (!powered_) return m;   // the H-bridge unpowered
    // simavr 1.6 implements fast PWM but not every mode; the duty is read from
    // the compare registers, as on the chip the waveform follows them.
    m.duty[0] = (d[kTccr1a] & kCom1a1) ? d[kOcr1al] : 0;
    m.duty[1] = (d[kTccr1a] & kCom1b1) ? d[kOcr1bl] : 0;
    m.portc = d[kPortc];
    m.ddrc = d[kDdrc];
    return m;
}

void AvrNode::set_adc_millivolts(uint8_t channel, uint16_t mv) {
    avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + (channel & 7)), uint32_t(mv));
}

bool AvrNode::sample_adc_from(uint8_t channel, std::function<uint16_t()> source) {
    if (!adc_on_demand_) {
        if (!AdcOnDemand::available(avr_)) return false;
        adc_on_demand_ = std::make_unique<AdcOnDemand>(avr_);
    }
    adc_on_demand_->set_source(channel, std::move(source));
    return true;
}

}  // namespace sim
