#include "report/uart_logs.hpp"

#include <fmt/format.h>

namespace sim {

UartLogs::UartLogs(const std::filesystem::path& all,
                   const std::vector<std::pair<uint16_t, std::filesystem::path>>& node_dirs)
    : all_(std::make_unique<std::ofstream>(all)) {
    for (const auto& [id, dir] : node_dirs)
        per_node_[id] = std::make_unique<std::ofstream>(dir / fmt::format("node-{}.log", id));
}

void UartLogs::write(uint16_t node_id, const std::string& line) {
    if (all_) *all_ << line << '\n';
    if (auto it = per_node_.find(node_id); it != per_node_.end()) *it->second << line << '\n';
}

}  // namespace sim
