#include "avr/shared_flash.hpp"

#include <cstring>
#include <mutex>

extern "C" {
#include <sim_avr.h>
}

namespace sim {

namespace {
// The arrays in use, each held by the nodes that read it; a node finds its bytes among them.
std::mutex registry_mutex;
std::vector<std::weak_ptr<const std::vector<uint8_t>>> registry;

std::shared_ptr<const std::vector<uint8_t>> shared_copy(const uint8_t* flash, size_t bytes) {
    const std::lock_guard<std::mutex> lock(registry_mutex);
    for (auto it = registry.begin(); it != registry.end();) {
        auto copy = it->lock();
        if (!copy) {
            it = registry.erase(it);
            continue;
        }
        if (copy->size() == bytes && std::memcmp(copy->data(), flash, bytes) == 0) return copy;
        ++it;
    }
    // Not make_shared: an expired entry would keep the array's memory until it is erased.
    std::shared_ptr<const std::vector<uint8_t>> copy(new std::vector<uint8_t>(flash, flash + bytes));
    registry.push_back(copy);
    return copy;
}
}  // namespace

bool SharedFlash::may_write_flash(const uint8_t* flash, size_t bytes) {
    for (size_t i = 0; i + 1 < bytes; i += 2) {
        const unsigned word = flash[i] | unsigned(flash[i + 1]) << 8;
        if (word == 0x95E8 || word == 0x95F8) return true;
    }
    return false;
}

SharedFlash::SharedFlash(avr_t* avr) : avr_(avr) {
    const size_t bytes = size_t(avr_->flashend) + 1;
    if (!avr_->flash || may_write_flash(avr_->flash, bytes)) return;
    copy_ = shared_copy(avr_->flash, bytes);
    own_ = avr_->flash;
    // simavr only reads the array through this pointer (fetches, LPM); SPM would write it.
    avr_->flash = const_cast<uint8_t*>(copy_->data());
}

SharedFlash::~SharedFlash() { unshare(); }

void SharedFlash::unshare() {
    if (!copy_) return;
    avr_->flash = own_;   // never written while shared: the same bytes
    copy_.reset();
}

}  // namespace sim
