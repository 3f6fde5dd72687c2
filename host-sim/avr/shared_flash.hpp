#pragma once
// One copy of a program's flash for every node that runs it. simavr gives each core its own
// 128 KiB flash array and fetches every instruction from it: a fleet of 100 robots running the
// same image keeps 100 copies of the same hot code in the host's caches, a cache miss at
// every wake-up of every node. Nodes whose flash holds the same bytes read one array instead
// (the instructions, their cycles and every event stay the same: only the host's memory
// traffic changes). A program that can write its own flash (an SPM instruction anywhere in
// it) keeps its private array, and so does a node before gdb can write to it (unshare).
#include <cstdint>
#include <memory>
#include <vector>

struct avr_t;

namespace sim {

class SharedFlash {
public:
    // After avr_load_firmware: points avr->flash at the process's array with the same bytes
    // (a copy of this node's if there is none yet), unless the program has an SPM instruction.
    explicit SharedFlash(avr_t* avr);
    ~SharedFlash();   // the node's own array back in avr->flash (avr_terminate frees it)
    SharedFlash(const SharedFlash&) = delete;
    SharedFlash& operator=(const SharedFlash&) = delete;

    bool shared() const { return bool(copy_); }
    // The node reads (and may write) its own array again, with the same bytes.
    void unshare();

    // An SPM (0x95E8) or SPM Z+ (0x95F8) opcode at any word of `flash`: such a program may
    // write its flash (data that happens to read as one only costs the sharing).
    static bool may_write_flash(const uint8_t* flash, size_t bytes);

private:
    avr_t* avr_;
    uint8_t* own_ = nullptr;   // simavr's array, with the same bytes as the shared one
    std::shared_ptr<const std::vector<uint8_t>> copy_;
};

}  // namespace sim
