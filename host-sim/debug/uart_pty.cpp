#include "debug/uart_pty.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "timeline/sim_error.hpp"
#include "timeline/node.hpp"

namespace sim {

UartPty::UartPty(const std::string& link) : link_(link) {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0)
        throw SimError(std::string("cannot open a pty: ") + std::strerror(errno));
    slave_path_ = ptsname(master_);
    slave_ = open(slave_path_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (slave_ < 0) throw SimError("cannot open " + slave_path_ + ": " + std::strerror(errno));
    termios t;
    tcgetattr(slave_, &t);
    cfmakeraw(&t);  // a serial line: no echo, no line editing, no CR/LF mapping
    cfsetspeed(&t, B115200);
    tcsetattr(slave_, TCSANOW, &t);
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    if (!link_.empty()) {
        unlink(link_.c_str());
        if (symlink(slave_path_.c_str(), link_.c_str()) != 0)
            throw SimError("cannot link " + link_ + " to " + slave_path_ + ": " + std::strerror(errno));
    }
}

UartPty::~UartPty() {
    if (!link_.empty()) unlink(link_.c_str());
    if (slave_ >= 0) close(slave_);
    if (master_ >= 0) close(master_);
}

void UartPty::attach(Node& node) {
    node_ = &node;
    auto previous = node.on_uart_byte;
    node.on_uart_byte = [this, previous](uint8_t b, uint64_t cycle) {
        if (previous) previous(b, cycle);
        // A reader that does not keep up loses bytes, as on a real line: never block the simulation.
        (void)!write(master_, &b, 1);
    };
}

void UartPty::poll_input() {
    if (!node_) return;
    char buf[256];
    for (;;) {
        const ssize_t n = read(master_, buf, sizeof buf);
        if (n <= 0) break;
        node_->inject_uart(node_->global_cycle(), std::string(buf, size_t(n)));
    }
}

}  // namespace sim
