#pragma once
// The emulated programmer on a pseudo-terminal, as a USB serial adapter (or
// the MIB510's RS-232 port) appears: avrdude -c stk500v1|mib510 -P /dev/pts/N.
//
// avrdude opens the slave side for each run and closes it at the end: while
// nobody has it open the master polls POLLHUP (and reads EIO), so a session
// is one open..close of the slave. Baud rate and termios settings are the
// slave's business and change nothing here; Linux ptys have no modem lines.
//
// After the sessions the same port carries the booted robot's UART0, as the
// MIB510's port carries the mote's UART when it is not in ISP mode.
#include <string>

#include "programmer/stk500_server.hpp"

namespace sim {
class Node;
}

namespace sim::stk500 {

class PtyPort : public Port {
public:
    // Opens a pty pair, raw; `link` (optional) becomes a symlink to the slave (an existing
    // symlink there is replaced, anything else is an error). Throws std::runtime_error.
    explicit PtyPort(Atmega128Part& part, const std::string& link = "");
    ~PtyPort() override;

    const std::string& path() const { return path_; }  // the slave, /dev/pts/N
    std::string address() const override { return path_; }

    // The robot's UART0 on the port: what the node sends is written to the pty (held there
    // until someone reads it; dropped once the pty's buffer is full, as on a line nobody
    // listens to), what is written to the pty reaches the node at the next poll_input().
    void attach(Node& node);
    void poll_input();

private:
    int wait_for_host(const std::atomic<bool>& stop) override;  // until a program opens the slave
    void end_connection(int fd) override;

    int master_ = -1;
    std::string path_, link_;
    Node* node_ = nullptr;
};

}  // namespace sim::stk500
