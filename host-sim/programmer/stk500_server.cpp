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
}  // namespace

Server::Server(Atmega128Part& part, uint16_t port) : part_(part) {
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

bool Server::serve_session(const std::atomic<bool>& stop) {
    if (!wait_readable(listen_fd_, stop)) return false;
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) return !stop;
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);

    Protocol protocol(part_);
    protocol.target_connected = target_connected;
    protocol.trace_enabled = bool(on_trace);
    size_t traced = 0;
    bool ended = false;
    uint8_t buf[4096];
    while (wait_readable(fd, stop)) {
        const ssize_t n = read(fd, buf, sizeof buf);
        if (n <= 0) {  // the client closed the connection: the session is over
            ended = true;
            break;
        }
        const std::vector<uint8_t> reply = protocol.feed(buf, size_t(n));
        for (size_t off = 0; off < reply.size();) {
            const ssize_t w = write(fd, reply.data() + off, reply.size() - off);
            if (w <= 0) {
                if (errno == EINTR) continue;
                ended = true;
                break;
            }
            off += size_t(w);
        }
        if (on_trace)
            for (; traced < protocol.trace().size(); ++traced) on_trace(protocol.trace()[traced]);
        if (ended) break;
    }
    close(fd);
    if (ended) ++sessions_;
    return ended;
}

}  // namespace sim::stk500
