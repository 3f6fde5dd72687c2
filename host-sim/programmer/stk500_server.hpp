#pragma once
// Where the emulated programmer meets avrdude: a Port serves one avrdude
// session at a time, each a fresh protocol state on the same simulated part.
// A session is one connection (TCP) or open..close of the serial port (pty)
// in which the host sent something: a probe that connects and goes unheard
// is not one.
// Server is a loopback TCP port (avrdude's -P net:127.0.0.1:PORT); PtyPort
// (stk500_pty.hpp) a pseudo-terminal, as a USB serial adapter appears.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "programmer/stk500_part.hpp"
#include "programmer/stk500_protocol.hpp"

namespace sim::stk500 {

class Port {
public:
    explicit Port(Atmega128Part& part) : part_(part) {}
    virtual ~Port() = default;
    Port(const Port&) = delete;
    Port& operator=(const Port&) = delete;

    // Waits for avrdude and serves it until it goes. Returns false when
    // `stop` became true before a session ended (checked every 100 ms).
    bool serve_session(const std::atomic<bool>& stop);
    // What avrdude's -P takes to reach this port.
    virtual std::string address() const = 0;

    bool target_connected = true;       // see Protocol::target_connected
    bool mib510 = false;                // see Protocol::mib510
    std::function<void(const std::string&)> on_trace;  // protocol trace lines, if set
    unsigned sessions() const { return sessions_; }
    // The last session ended with the part still in programming mode (or, on a MIB510, in
    // ISP mode): avrdude was cut off mid-way.
    bool last_session_cut_off() const { return cut_off_; }

protected:
    // The byte stream of the next host (a TCP connection, a pty master; either may be
    // non-blocking), -1 on stop or error; then its end.
    virtual int wait_for_host(const std::atomic<bool>& stop) = 0;
    virtual void end_connection(int fd) = 0;

    Atmega128Part& part_;

private:
    enum class Outcome { Served, Unheard, Stopped };
    // Serves the host on fd until it closes or hangs up, or `stop`; `cut_off`: it went in
    // programming mode.
    Outcome serve_stream(int fd, const std::atomic<bool>& stop, bool& cut_off);

    unsigned sessions_ = 0;
    bool cut_off_ = false;
};

class Server : public Port {
public:
    // Binds 127.0.0.1:port (0: the OS picks a free port). Throws std::runtime_error.
    Server(Atmega128Part& part, uint16_t port);
    ~Server() override;

    uint16_t port() const { return port_; }
    std::string address() const override { return "net:127.0.0.1:" + std::to_string(port_); }

private:
    int wait_for_host(const std::atomic<bool>& stop) override;  // accepts a client
    void end_connection(int fd) override;

    int listen_fd_ = -1;
    uint16_t port_ = 0;
};

}  // namespace sim::stk500
