#include "programmer/stk500_pty.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "timeline/node.hpp"

namespace sim::stk500 {

namespace {
std::runtime_error sys_error(const std::string& what) {
    return std::runtime_error(what + ": " + std::strerror(errno));
}

// Replaces a symlink at `link` (never another kind of file) with one to `target`.
void make_link(const std::string& link, const std::string& target) {
    struct stat st {};
    if (lstat(link.c_str(), &st) == 0) {
        if (!S_ISLNK(st.st_mode)) throw std::runtime_error("--pty-link " + link + " exists and is not a symlink");
        unlink(link.c_str());
    }
    if (symlink(target.c_str(), link.c_str()) != 0) throw sys_error("cannot link " + link + " to " + target);
}
}  // namespace

PtyPort::PtyPort(Atmega128Part& part, const std::string& link) : Port(part) {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (master_ < 0) throw sys_error("cannot open a pty");
    if (grantpt(master_) != 0 || unlockpt(master_) != 0) {
        close(master_);
        throw sys_error("cannot open a pty");
    }
    path_ = ptsname(master_);
    // On Linux the master's termios are the slave's: raw 8N1, no echo, no CR/LF mapping, until
    // the program that opens the slave sets its own (avrdude: raw too).
    termios t {};
    tcgetattr(master_, &t);
    cfmakeraw(&t);
    cfsetspeed(&t, B115200);
    tcsetattr(master_, TCSANOW, &t);
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    if (!link.empty()) {
        try {
            make_link(link, path_);
        } catch (...) {
            close(master_);
            throw;
        }
        link_ = link;
    }
}

PtyPort::~PtyPort() {
    if (!link_.empty()) {  // only our own link: a later programmer may have taken the name
        char target[256] = {};
        if (readlink(link_.c_str(), target, sizeof target - 1) > 0 && path_ == target) unlink(link_.c_str());
    }
    if (master_ >= 0) close(master_);
}

int PtyPort::wait_for_host(const std::atomic<bool>& stop) {
    for (;;) {  // while nobody has the slave open, the master polls POLLHUP
        pollfd p{master_, POLLIN, 0};
        if (poll(&p, 1, 0) < 0 && errno != EINTR) return -1;
        if (!(p.revents & POLLHUP)) return master_;
        if (p.revents & POLLIN) {  // left by a program that came and went between two looks
            uint8_t junk[256];
            while (read(master_, junk, sizeof junk) > 0) {
            }
        }
        if (stop) return -1;
        usleep(5000);
    }
}

// Answers the closed side never read must not greet the next session (or the monitor): they
// wait in the slave's input queue, which only the slave side can flush.
void PtyPort::end_connection(int) {
    tcflush(master_, TCIOFLUSH);
    const int slave = open(path_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
    if (slave < 0) return;
    tcflush(slave, TCIOFLUSH);
    close(slave);
}

void PtyPort::attach(Node& node) {
    node_ = &node;
    auto previous = node.on_uart_byte;
    node.on_uart_byte = [this, previous](uint8_t b, uint64_t cycle) {
        if (previous) previous(b, cycle);
        (void)!write(master_, &b, 1);  // never blocks the simulation: a full pty drops the byte
    };
}

void PtyPort::poll_input() {
    if (!node_) return;
    char buf[256];
    for (;;) {
        const ssize_t n = read(master_, buf, sizeof buf);  // EIO while nobody has the slave open
        if (n <= 0) break;
        node_->inject_uart(node_->global_cycle(), std::string(buf, size_t(n)));
    }
}

}  // namespace sim::stk500
