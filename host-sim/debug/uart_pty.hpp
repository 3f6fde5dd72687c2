#pragma once
// A simulated node's UART0 on a pseudo-terminal, so the same tools that read
// a real robot's USB-serial adapter (`alley monitor --port ...`, screen,
// minicom) attach to a simulated one. Bytes the node sends go to the pty;
// bytes typed on it are delivered to the node's UART input.
#include <cstdint>
#include <string>

namespace sim {

class Node;

class UartPty {
public:
    // Opens a pty; `link` (optional) becomes a symlink to its slave device.
    explicit UartPty(const std::string& link = "");
    ~UartPty();
    UartPty(const UartPty&) = delete;
    UartPty& operator=(const UartPty&) = delete;

    const std::string& path() const { return slave_path_; }

    // Taps the node's UART output (keeps any handler already installed).
    void attach(Node& node);  // a simavr or a native node
    // Delivers what was typed on the pty since the last call to the node.
    void poll_input();

private:
    int master_ = -1, slave_ = -1;  // the slave is held open so output is buffered until a reader opens it
    std::string slave_path_, link_;
    Node* node_ = nullptr;
};

}  // namespace sim
