#pragma once
// The radio link's security (docs/security.md, "Frame format"): the key store read at boot,
// the sender's frame counter, the receivers' replay guard and the counters of what was
// dropped. RadioLink (app/radio_link.hpp) asks it for each frame's auxiliary header and
// nonce, hands the radio its RX hook, and passes every secured frame through accept().
//   boot(radio, log)   key store -> radio KEY0; "security: on level L key K" (never the key)
//   announce_off(log)  without a valid key: "security: OFF (...)", once (the first heartbeat)
//   on()               a valid key: frames are secured, unsecured ones dropped
//   aux(a)             the next frame's auxiliary header (false: counters exhausted)
//   rx_hook()          for Radio::service(): the nonce of each secured frame at the FIFO head
//   accept(f, d)       decode, MIC, replay: Ok or the reason it is dropped (counted)
//   persist()          at the end of a comm window: the replay floors into EEPROM
#include <stdint.h>

#include "core/frame_counter.hpp"
#include "core/key_store.hpp"
#include "core/log.hpp"
#include "core/replay_guard.hpp"
#include "drivers/cc2420.hpp"
#include "hal/flash_string.hpp"
#include "net/frame.hpp"
#include "net/security.hpp"

namespace app {

// The bytes before the message: MAC header and auxiliary header (authenticated, in the clear).
constexpr uint8_t kSecuredHead = net::kHeaderSize + net::kAuxHeaderSize;

// Radio::service()'s hook: the head of a frame secured at this node's level and key index
// gets its nonce (source address, frame counter, level) and is decrypted in the FIFO.
struct SecuredRxHook {
    static constexpr uint8_t kHead = kSecuredHead;
    uint8_t level, key_index;
    bool operator()(const uint8_t* head, uint8_t body, uint8_t (&nonce)[13], uint8_t& clear) const {
        const uint16_t fc = uint16_t(head[0] | (head[1] << 8));
        if (fc != net::fcf::kAlleySecured) return false;   // decode_secured_frame says why
        net::AuxHeader a;
        if (net::read_aux(head + net::kHeaderSize, a) != net::AuxError::Ok || a.level != level ||
            a.key_index != key_index)
            return false;
        const uint8_t mic = net::mic_size(level);
        if (body < kSecuredHead + mic) return false;
        net::make_nonce(uint16_t(head[7] | (head[8] << 8)), a.counter, level, nonce);
        clear = net::level_encrypts(level) ? kSecuredHead : uint8_t(body - mic);
        return true;
    }
};

template <class Board>
class LinkSecurity {
public:
    // Senders whose replay floors are kept (beyond: the least recently heard is replaced).
    static constexpr uint8_t kSenders = 12;
    using Eeprom = typename Board::Eeprom;

    template <class Radio, class Log>
    void boot(Radio& radio, Log& log) {
        core::KeyStore ks;
        const core::KeyStatus st = core::read_key_store<Eeprom>(ks);
        on_ = st == core::KeyStatus::Ok && net::level_supported(ks.level);
        const bool keyed = on_ && radio.enable_security(ks.key, net::mic_size(ks.level));
        volatile uint8_t* v = ks.key;
        for (uint8_t i = 0; i < core::kKeyLength; ++i) v[i] = 0;
        if (on_ && !keyed) {
            on_ = false;
            log << HAL_FLASH_STR("security: OFF (error: the radio did not take the key)");
            log.end();
            return;
        }
        if (on_) {
            level_ = ks.level;
            key_index_ = ks.key_index;
            counter_.boot();
            replay_.boot();
            log << HAL_FLASH_STR("security: on level ") << level_ << HAL_FLASH_STR(" key ") << key_index_;
            log.end();
            return;
        }
        status_ = st;
        off_pending_ = true;
    }
    // Security off: the boot's verdict, said at the first heartbeat rather than during the boot,
    // whose timing an unkeyed fleet keeps exactly (the first slot message comes in during it).
    template <class Log>
    void announce_off(Log& log) {
        if (!off_pending_) return;
        off_pending_ = false;
        if (status_ == core::KeyStatus::Blank) {
            log << HAL_FLASH_STR("security: OFF (no key in EEPROM)");
        } else {
            log << HAL_FLASH_STR("security: OFF (key store ") << core::key_status_name(status_) << HAL_FLASH_STR(")");
        }
        log.end();
    }
    bool on() const { return on_; }
    uint8_t level() const { return level_; }
    uint8_t mic() const { return net::mic_size(level_); }
    SecuredRxHook rx_hook() const { return SecuredRxHook{level_, key_index_}; }

    // The next frame's auxiliary header; false once the counter space is used up (never sent).
    bool aux(net::AuxHeader& a) {
        a.level = level_;
        a.key_index = key_index_;
        a.counter = counter_.next();
        if (a.counter != core::kFrameCounterExhausted) return true;
        ++exhausted_;
        return false;
    }
    // The bytes after the length byte the radio leaves in the clear (authenticated only).
    uint8_t clear_len(uint8_t frame_len) const {
        return net::level_encrypts(level_) ? kSecuredHead : frame_len;
    }

    // A frame from the radio: decoded at this node's level and key index, its MIC checked by
    // the radio (the last MIC byte is 0x00), its counter newer than the sender's last.
    template <class Frame>
    net::FrameError accept(const Frame& f, net::DataFrame& d) {
        net::AuxHeader a;
        net::FrameError e = net::decode_secured_frame(f.data, f.len, false, net::SecurityPolicy{level_, key_index_}, d, a);
        if (e != net::FrameError::Ok) return e;
        if (f.sec != cc2420::kRxSecChecked || f.data[f.len - 1] != cc2420::sec::kMicOk) return net::FrameError::MicFail;
        if (!replay_.accept(d.src, a.counter)) return net::FrameError::Replay;
        return net::FrameError::Ok;
    }

    void persist() {
        if (!on_) return;
        replay_.persist();
        counter_.top_up();
    }
    uint16_t exhausted() const { return exhausted_; }

private:
    core::FrameCounter<Eeprom> counter_;
    core::ReplayGuard<Eeprom, kSenders> replay_;
    bool on_ = false, off_pending_ = false;
    core::KeyStatus status_ = core::KeyStatus::Blank;
    uint8_t level_ = 0, key_index_ = 0;
    uint16_t exhausted_ = 0;
};

}  // namespace app
