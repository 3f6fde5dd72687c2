#include "programmer/stk500_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace sim::stk500 {

namespace {
std::runtime_error sys_error(const std::string& what) {
    return std::runtime_error(what + ": " + std::strerror(errno));
}

// Waits until fd is readable; false on stop (a pending read, e.g. the end
// of a session that has just closed, still wins over a stop) or error.
bool wait_readable(int fd, const std::atomic<bool>& stop) {
    for (;;) {
        pollfd p{fd, POLLIN, 0};
        const int r = poll(&p, 1, 100);
        if (r > 0) return true;
        if (r < 0 && errno != EINTR) return false;
        if (stop) return false;
    }
}

// Writes all of it, waiting while a non-blocking fd is full; false when the peer has gone.
bool write_all(int fd, const uint8_t* data, size_t n, const std::atomic<bool>& stop) {
    for (size_t off = 0; off < n;) {
        const ssize_t w = write(fd, data + off, n - off);
        if (w > 0) {
            off += size_t(w);
        } else if (w < 0 && errno == EAGAIN) {
            pollfd p{fd, POLLOUT, 0};
            if (poll(&p, 1, 100) < 0 && errno != EINTR) return false;
            if (stop) return false;
        } else if (!(w < 0 && errno == EINTR)) {
            return false;
        }
    }
    return true;
}
}  // namespace

Server::Server(Atmega128Part& part, uint16_t port) : Port(part) {
    listen_fd_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (listen_fd_ < 0) throw sys_error("socket");
    const int one = 1;
    setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // loopback only: never reachable from the network
    a.sin_port = htons(port);
    if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        close(listen_fd_);
        throw sys_error("bind 127.0.0.1:" + std::to_string(port));
    }
    if (listen(listen_fd_, 1) != 0) throw sys_error("listen");
    socklen_t len = sizeof a;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
}

Server::~Server() {
    if (listen_fd_ >= 0) close(listen_fd_);
}

int Server::wait_for_host(const std::atomic<bool>& stop) {
    while (wait_readable(listen_fd_, stop)) {
        const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
        if (fd < 0) continue;
        const int one = 1;
        setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        return fd;
    }
    return -1;
}

void Server::end_connection(int fd) { close(fd); }

bool Port::serve_session(const std::atomic<bool>& stop) {
    for (;;) {
        const int fd = wait_for_host(stop);
        if (fd < 0) return false;
        bool cut_off = false;
        const Outcome r = serve_stream(fd, stop, cut_off);
        end_connection(fd);
        if (r == Outcome::Served) {  // counted once the port is ready for the next
            ++sessions_;
            cut_off_ = cut_off;
            return true;
        }
        if (r == Outcome::Stopped) return false;
    }
}

Port::Outcome Port::serve_stream(int fd, const std::atomic<bool>& stop, bool& cut_off) {
    Protocol protocol(part_);
    protocol.target_connected = target_connected;
    protocol.mib510 = mib510;
    protocol.trace_enabled = bool(on_trace);
    size_t traced = 0;
    bool ended = false;  // by the peer
    bool heard = false;
    uint8_t buf[4096];
    while (wait_readable(fd, stop)) {
        const ssize_t n = read(fd, buf, sizeof buf);
        if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        if (n <= 0) {  // closed (TCP) or hung up (EIO on a pty master): the session is over
            ended = true;
            break;
        }
        heard = true;
        const std::vector<uint8_t> reply = protocol.feed(buf, size_t(n));
        const bool sent = write_all(fd, reply.data(), reply.size(), stop);
        if (on_trace)
            for (; traced < protocol.trace().size(); ++traced) on_trace(protocol.trace()[traced]);
        if (!sent) {
            ended = !stop;
            break;
        }
    }
    if (!ended) return Outcome::Stopped;
    if (!heard) return Outcome::Unheard;
    cut_off = protocol.in_progmode() || protocol.in_mib510_isp();
    return Outcome::Served;
}

}  // namespace sim::stk500
