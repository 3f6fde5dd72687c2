#pragma once
// The log text of a firmware image and the expansion of its log tokens. Our images keep the
// characters of their log strings in the ELF section .alley_log, not in flash, and send
// each as a token: core::log_token::kEscape and the string's offset in that section
// (firmware/core/log_token.hpp). LogExpander turns a node's UART bytes back into the text,
// so every UART consumer (the lines, uart.log, the ptys) sees what the firmware logged.
// An image without the section (a foreign image, a HEX without its ELF) passes through.
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/log_token.hpp"

namespace sim {

class LogText {
public:
    // The section's bytes: NUL-terminated strings, each starting at its offset.
    explicit LogText(const std::vector<uint8_t>& section);
    // The string that starts at `offset`, or nullptr when none does (a token of another image).
    const std::string* at(uint16_t offset) const;
    size_t size() const { return strings_.size(); }

private:
    std::unordered_map<uint16_t, std::string> strings_;
};

class LogExpander {
public:
    explicit LogExpander(std::shared_ptr<const LogText> text = nullptr) : text_(std::move(text)) {}
    // One byte from the UART at time `at`; `emit(byte, at)` is called for each byte of the
    // text it stands for (none while a token is incomplete), a token's text at the time of its
    // first byte, as the characters would have started. An unknown token becomes
    // "<log token 0xNNNN?>"; a token cut short (a reset) gives its bytes as they came.
    template <class Emit>
    void feed(uint8_t b, uint64_t at, Emit&& emit) {
        if (!text_) return emit(b, at);
        if (have_ == 0) {
            if (b != core::log_token::kEscape) return emit(b, at);
            pending_[have_++] = b;
            started_ = at;
            return;
        }
        if (!(b & 0x80)) {   // not a token byte: the token was cut
            for (uint8_t i = 0; i < have_; ++i) emit(pending_[i], started_);
            have_ = 0;
            return feed(b, at, emit);
        }
        pending_[have_++] = b;
        if (have_ < core::log_token::kBytes) return;
        have_ = 0;
        for (char c : expand(pending_[1], pending_[2])) emit(uint8_t(c), started_);
    }

private:
    std::string expand(uint8_t high, uint8_t low) const;

    std::shared_ptr<const LogText> text_;
    uint8_t pending_[core::log_token::kBytes] = {};
    uint8_t have_ = 0;
    uint64_t started_ = 0;
};

}  // namespace sim
