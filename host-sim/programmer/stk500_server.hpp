#pragma once
// The emulated STK500v1 programmer on a loopback TCP port: one avrdude
// session at a time, each a fresh protocol state on the same simulated part.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "programmer/stk500_part.hpp"
#include "programmer/stk500_protocol.hpp"

namespace sim::stk500 {

class Server {
public:
    // Binds 127.0.0.1:port (0: the OS picks a free port). Throws std::runtime_error.
    Server(Atmega128Part& part, uint16_t port);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    uint16_t port() const { return port_; }

    // Waits for a client and serves it until it disconnects. Returns false
    // when `stop` became true before a session ended (checked every 100 ms).
    bool serve_session(const std::atomic<bool>& stop);

    bool target_connected = true;       // see Protocol::target_connected
    std::function<void(const std::string&)> on_trace;  // protocol trace lines, if set
    unsigned sessions() const { return sessions_; }

private:
    Atmega128Part& part_;
    int listen_fd_ = -1;
    uint16_t port_ = 0;
    unsigned sessions_ = 0;
};

}  // namespace sim::stk500
