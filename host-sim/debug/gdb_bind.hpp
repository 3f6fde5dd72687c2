#pragma once
// simavr 1.6's gdb server binds INADDR_ANY (sim_gdb.c: a sockaddr_in left zero but for its
// port), so a halted node's memory is open to anyone who can reach the machine. This moves
// that listening socket to the address we choose: it finds the socket avr_gdb_init made (the
// one new TCP listener on the port, checked with getsockname) and puts one bound to the chosen
// address on the same port in its place, on the same file descriptor, which simavr keeps
// polling and accepting on (docs/simavr-workarounds.md).
#include <set>
#include <string>

namespace sim {

// The file descriptors of this process's listening TCP/IPv4 sockets.
std::set<int> tcp_listeners();

// Of the listeners not in `before`, the one on `port` (any port if 0) bound to 0.0.0.0; throws
// SimError naming what it found if there is not exactly one.
int find_new_listener(const std::set<int>& before, int port);

// Rebinds listening socket `fd` (bound to 0.0.0.0:P) to `address`:P on the same fd; returns P.
// Throws SimError on a bad address or a failed bind (another process took the port meanwhile).
int rebind_listener(int fd, const std::string& address);

// The port a socket is bound to.
int bound_port(int fd);

}  // namespace sim
