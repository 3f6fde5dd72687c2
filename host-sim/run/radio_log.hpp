#pragma once
// The run's radio event log, radio.csv in the output directory (docs/trace-format.md "Radio
// events"): every frame put on air, every listening receiver's fate of it, CCA busy and clear,
// RF on and off, per node by id. Lines are written as the medium reports them (a frame when it
// is announced, a reception at its end), so they are in time order only within a few ms;
// readers sort by time.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "radio/medium.hpp"

namespace sim {

class RadioLog {
public:
    // node_ids: per medium index; indices past them (attackers' antennas) are written as a0, a1...
    // Throws OutputError when the file cannot be written.
    RadioLog(const std::filesystem::path& path, std::vector<uint16_t> node_ids);
    ~RadioLog();
    RadioLog(const RadioLog&) = delete;
    RadioLog& operator=(const RadioLog&) = delete;

    void write(const RadioEvent& e);
    void attach(Medium& medium);
    void close();   // throws OutputError on a write error

private:
    std::FILE* file_ = nullptr;
    std::filesystem::path path_;
    std::vector<uint16_t> ids_;
};

}  // namespace sim
