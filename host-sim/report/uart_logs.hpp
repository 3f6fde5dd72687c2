#pragma once
// The UART logs a run writes: uart.log (every node's lines, in timeline order) and node-ID.log
// (one node's), each line as Timeline::format_line gives it.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sim {

class UartLogs {
public:
    UartLogs() = default;   // writes nothing
    // uart.log at `all`; per node id, the folder its node-ID.log goes into.
    UartLogs(const std::filesystem::path& all, const std::vector<std::pair<uint16_t, std::filesystem::path>>& node_dirs);

    void write(uint16_t node_id, const std::string& line);
    bool writes() const { return all_ || !per_node_.empty(); }   // false: write() would do nothing

private:
    std::unique_ptr<std::ofstream> all_;
    std::map<uint16_t, std::unique_ptr<std::ofstream>> per_node_;
};

}  // namespace sim
