#pragma once
// The log text of a firmware image and the expansion of its log tokens. Our images keep the
// characters of their log strings in the ELF section .alley_log, not in flash, and send
// each as a token: core::log_token::kEscape and the string's offset in that section
// (firmware/core/log_token.hpp). LogExpander turns a node's UART bytes back into the text,
// so every UART consumer (the lines, uart.log, the ptys) sees what the firmware logged. A
// format line's string (core::Log::line) holds "{}" where each number goes: the expander
// writes the text up to it, then the digits of the number token that follows, and so on.
// An image without the section (a foreign image, a HEX without its ELF) passes through.
#include <algorithm>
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
    // "<log token 0xNNNN?>"; a token cut short (a reset) gives its bytes as they came; a format
    // whose numbers do not all come (a plain byte instead) keeps the rest's "{}" as they are.
    template <class Emit>
    void feed(uint8_t b, uint64_t at, Emit&& emit) {
        if (!text_) return emit(b, at);
        if (have_ == 0) {
            if (b == core::log_token::kEscape) {
                need_ = core::log_token::kBytes;
            } else if (core::log_token::is_number_escape(b)) {
                need_ = uint8_t(1 + core::log_token::number_bytes(b));
            } else {
                flush_format(at, emit);
                return emit(b, at);
            }
            pending_[have_++] = b;
            started_ = at;
            return;
        }
        if (!(b & 0x80)) {   // not a token byte: the token was cut
            flush_format(started_, emit);
            for (uint8_t i = 0; i < have_; ++i) emit(pending_[i], started_);
            have_ = 0;
            return feed(b, at, emit);
        }
        pending_[have_++] = b;
        if (have_ < need_) return;
        have_ = 0;
        if (pending_[0] == core::log_token::kEscape) {
            flush_format(started_, emit);
            write_format(expand(pending_[1], pending_[2]), emit);
        } else {
            for (char c : number_text()) emit(uint8_t(c), started_);
            if (format_waits_) {
                format_waits_ = false;
                write_format(std::move(format_rest_), emit);
            }
        }
    }

private:
    std::string expand(uint8_t high, uint8_t low) const;
    std::string number_text() const;   // the decimal of the number token in pending_

    // Text up to its first "{}" (all of it without one); the rest waits for a number.
    template <class Emit>
    void write_format(std::string text, Emit& emit) {
        const size_t at = text.find(core::log_token::kPlaceholder);
        for (size_t i = 0; i < std::min(at, text.size()); ++i) emit(uint8_t(text[i]), started_);
        if (at == std::string::npos) return;
        format_rest_ = text.substr(at + std::char_traits<char>::length(core::log_token::kPlaceholder));
        format_waits_ = true;
    }
    // A format still waiting for a number: its "{}" and the rest as they are.
    template <class Emit>
    void flush_format(uint64_t at, Emit& emit) {
        if (!format_waits_) return;
        format_waits_ = false;
        for (char c : std::string(core::log_token::kPlaceholder) + format_rest_) emit(uint8_t(c), at);
        format_rest_.clear();
    }

    std::shared_ptr<const LogText> text_;
    uint8_t pending_[core::log_token::kMaxNumberToken] = {};
    uint8_t have_ = 0, need_ = 0;
    uint64_t started_ = 0;
    std::string format_rest_;   // of a format line, after the "{}" a number token fills next
    bool format_waits_ = false;
};

}  // namespace sim
