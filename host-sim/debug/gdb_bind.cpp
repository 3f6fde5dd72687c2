#include "debug/gdb_bind.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "timeline/sim_error.hpp"

namespace sim {

namespace {

bool inet_name(int fd, sockaddr_in& a) {
    socklen_t len = sizeof a;
    return getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0 && len == sizeof a && a.sin_family == AF_INET;
}

bool is_tcp_listener(int fd) {
    int type = 0, accepting = 0;
    socklen_t len = sizeof type;
    if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_STREAM) return false;
    len = sizeof accepting;
    sockaddr_in a{};
    return getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &accepting, &len) == 0 && accepting == 1 && inet_name(fd, a);
}

}  // namespace

std::set<int> tcp_listeners() {
    std::set<int> fds;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd", ec)) {
        const std::string name = e.path().filename().string();   // kept: `end` points into it
        char* end = nullptr;
        const long fd = std::strtol(name.c_str(), &end, 10);
        if (end != nullptr && end != name.c_str() && *end == '\0' && is_tcp_listener(int(fd))) fds.insert(int(fd));
    }
    return fds;
}

int bound_port(int fd) {
    sockaddr_in a{};
    return inet_name(fd, a) ? ntohs(a.sin_port) : -1;
}

int find_new_listener(const std::set<int>& before, int port) {
    int found = -1, count = 0;
    for (const int fd : tcp_listeners()) {
        sockaddr_in a{};
        if (before.count(fd) != 0 || !inet_name(fd, a)) continue;
        if (port != 0 && ntohs(a.sin_port) != port) continue;
        ++count;
        if (a.sin_addr.s_addr == htonl(INADDR_ANY)) found = fd;
    }
    if (count != 1 || found < 0)
        throw SimError(fmt::format("cannot find simavr's gdb listening socket on port {} ({} new listeners, {} on "
                                   "0.0.0.0): not moving it to loopback, not opening it",
                                   port, count, found < 0 ? 0 : 1));
    return found;
}

int rebind_listener(int fd, const std::string& address) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    if (inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1)
        throw SimError(fmt::format("'{}' is not an IPv4 address", address));
    const int port = bound_port(fd);
    a.sin_port = htons(uint16_t(port));
    // The port is bound to 0.0.0.0 until the old socket goes, so it goes first (a connection
    // queued on it in between is reset); the new socket then takes its descriptor.
    close(fd);
    const int s = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (s < 0) throw SimError(fmt::format("gdb server: socket: {}", std::strerror(errno)));
    const int one = 1;
    setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || listen(s, 1) != 0) {
        const int err = errno;
        close(s);
        throw SimError(fmt::format("gdb server: cannot listen on {}:{}: {}", address, port, std::strerror(err)));
    }
    if (s != fd) {
        if (dup3(s, fd, O_CLOEXEC) < 0) {
            const int err = errno;
            close(s);
            throw SimError(fmt::format("gdb server: dup3: {}", std::strerror(err)));
        }
        close(s);
    }
    return port;
}

}  // namespace sim
