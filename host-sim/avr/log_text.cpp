#include "avr/log_text.hpp"

#include <fmt/format.h>

namespace sim {

LogText::LogText(const std::vector<uint8_t>& section) {
    size_t start = 0;
    for (size_t i = 0; i < section.size() && i <= core::log_token::kMaxOffset; ++i) {
        if (section[i]) continue;
        const auto* text = reinterpret_cast<const char*>(section.data());
        strings_.emplace(uint16_t(start), std::string(text + start, text + i));
        start = i + 1;
    }
}

const std::string* LogText::at(uint16_t offset) const {
    const auto it = strings_.find(offset);
    return it == strings_.end() ? nullptr : &it->second;
}

std::string LogExpander::expand(uint8_t high, uint8_t low) const {
    const uint16_t offset = core::log_token::offset(high, low);
    if (const std::string* s = text_->at(offset)) return *s;
    return fmt::format("<log token 0x{:04x}?>", offset);
}

std::string LogExpander::number_text() const {
    uint64_t magnitude = 0;
    for (uint8_t i = 1; i <= core::log_token::number_bytes(pending_[0]); ++i) magnitude = (magnitude << 7) | (pending_[i] & 0x7F);
    return (core::log_token::number_negative(pending_[0]) ? "-" : "") + std::to_string(magnitude);
}

}  // namespace sim
