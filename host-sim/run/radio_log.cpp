#include "run/radio_log.hpp"

#include <fmt/format.h>

#include "timeline/sim_error.hpp"

namespace sim {

RadioLog::RadioLog(const std::filesystem::path& path, std::vector<uint16_t> node_ids)
    : path_(path), ids_(std::move(node_ids)) {
    file_ = std::fopen(path.string().c_str(), "w");
    if (!file_) throw OutputError(fmt::format("cannot write '{}'", path.string()));
    std::fputs("t_s,node,event,frame,peer,value\n", file_);
}

RadioLog::~RadioLog() {
    if (file_) (void)std::fclose(file_);   // close() reports a failed write; here the run has failed already
}

void RadioLog::attach(Medium& medium) {
    medium.set_log([this](const RadioEvent& e) { write(e); });
}

void RadioLog::write(const RadioEvent& e) {
    if (!file_) return;
    const auto name = [&](int i) {
        return size_t(i) < ids_.size() ? fmt::format("{}", ids_[size_t(i)]) : fmt::format("a{}", size_t(i) - ids_.size());
    };
    const std::string peer = e.peer >= 0 ? name(e.peer) : std::string();
    const char* kind = radio_event_name(e.kind);
    const std::string frame = e.frame ? fmt::format("{}", e.frame) : std::string();
    switch (e.kind) {
    case RadioEvent::Tx:
    case RadioEvent::Energy:
        // to the ns: the pcap holds the frames in (start, id) order, and readers join them by it
        fmt::print(file_, "{}.{:09d},{},{},{},,{:.0f}\n", e.t_ns / 1000000000u, e.t_ns % 1000000000u, name(e.node),
                   kind, frame, e.value);
        break;
    case RadioEvent::RxOk:
    case RadioEvent::RxBad:
    case RadioEvent::RxCollision:
    case RadioEvent::RxLost:
        fmt::print(file_, "{:.6f},{},{},{},{},{:.1f}\n", double(e.t_ns) * 1e-9, name(e.node), kind, frame, peer, e.value);
        break;
    default:
        fmt::print(file_, "{:.6f},{},{},,,\n", double(e.t_ns) * 1e-9, name(e.node), kind);
    }
}

void RadioLog::close() {
    if (!file_) return;
    const bool bad = std::ferror(file_) != 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (bad || !closed) throw OutputError(fmt::format("cannot write '{}'", path_.string()));
}

}  // namespace sim
