// The emulated programmer's pseudo-terminal: a session is one open..close of the slave in
// which the host sent something, as avrdude opens and closes a serial port per run.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <thread>
#include <vector>

#include "programmer/stk500_pty.hpp"

using namespace sim::stk500;

namespace {
// Reads n bytes from fd within a few seconds (fewer if they do not come).
std::vector<uint8_t> read_n(int fd, size_t n) {
    std::vector<uint8_t> got;
    while (got.size() < n) {
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, 5000) <= 0) break;
        uint8_t b[64];
        const ssize_t r = read(fd, b, std::min(sizeof b, n - got.size()));
        if (r <= 0) break;
        got.insert(got.end(), b, b + r);
    }
    return got;
}

struct Serving {
    explicit Serving(PtyPort& port, unsigned sessions) {
        thread = std::thread([&port, sessions, this] {
            while (port.sessions() < sessions && port.serve_session(stop)) {
            }
        });
    }
    ~Serving() {
        stop = true;
        thread.join();
    }
    std::atomic<bool> stop{false};
    std::thread thread;
};
}  // namespace

TEST(PtyPort, EachOpenAndCloseOfTheSlaveIsASession) {
    Atmega128Part part;
    PtyPort port(part);
    ASSERT_EQ(port.path().rfind("/dev/pts/", 0), 0u) << port.path();
    {
        Serving serving(port, 2);
        for (int session = 1; session <= 2; ++session) {
            const int fd = open(port.path().c_str(), O_RDWR | O_NOCTTY);
            ASSERT_GE(fd, 0);
            const uint8_t sync[2] = {0x30, 0x20};
            ASSERT_EQ(write(fd, sync, 2), 2);
            EXPECT_EQ(read_n(fd, 2), (std::vector<uint8_t>{0x14, 0x10})) << "session " << session;
            close(fd);
            for (int i = 0; i < 500 && port.sessions() < unsigned(session); ++i) usleep(10000);
            EXPECT_EQ(port.sessions(), unsigned(session));
            EXPECT_FALSE(port.last_session_cut_off());
        }
    }
}

TEST(PtyPort, AnOpenWithoutAByteIsNoSessionAndACutOffOneIsSaid) {
    Atmega128Part part;
    PtyPort port(part);
    Serving serving(port, 1);
    int fd = open(port.path().c_str(), O_RDWR | O_NOCTTY);  // a look at the port: not a session
    ASSERT_GE(fd, 0);
    usleep(50000);
    close(fd);
    usleep(50000);
    EXPECT_EQ(port.sessions(), 0u);
    fd = open(port.path().c_str(), O_RDWR | O_NOCTTY);
    const uint8_t enter[2] = {0x50, 0x20};  // ENTER_PROGMODE, then gone
    ASSERT_EQ(write(fd, enter, 2), 2);
    EXPECT_EQ(read_n(fd, 2), (std::vector<uint8_t>{0x14, 0x10}));
    close(fd);
    for (int i = 0; i < 500 && port.sessions() < 1; ++i) usleep(10000);
    EXPECT_EQ(port.sessions(), 1u);
    EXPECT_TRUE(port.last_session_cut_off());
}

TEST(PtyPort, AnswersTheClosedSideNeverReadDoNotGreetTheNextOpener) {
    Atmega128Part part;
    PtyPort port(part);
    Serving serving(port, 1);
    int fd = open(port.path().c_str(), O_RDWR | O_NOCTTY);
    ASSERT_GE(fd, 0);
    const uint8_t sync[2] = {0x30, 0x20};
    ASSERT_EQ(write(fd, sync, 2), 2);
    pollfd p{fd, POLLIN, 0};
    ASSERT_EQ(poll(&p, 1, 5000), 1);  // the answer is there, and never read
    close(fd);
    for (int i = 0; i < 500 && port.sessions() < 1; ++i) usleep(10000);
    ASSERT_EQ(port.sessions(), 1u);
    fd = open(port.path().c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    uint8_t b[4];
    EXPECT_EQ(read(fd, b, sizeof b), -1);  // nothing waiting (EAGAIN)
    EXPECT_EQ(errno, EAGAIN);
    close(fd);
}

TEST(PtyPort, LinkPointsAtTheSlaveAndGoesWithThePort) {
    Atmega128Part part;
    char dir[] = "/tmp/alley-pty-test-XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    const std::string link = std::string(dir) + "/ttyMIB0";
    {
        PtyPort port(part, link);
        char target[256] = {};
        ASSERT_GT(readlink(link.c_str(), target, sizeof target - 1), 0);
        EXPECT_EQ(port.path(), target);
        EXPECT_THROW(PtyPort(part, dir), std::runtime_error);  // a directory is not replaced
    }
    EXPECT_NE(access(link.c_str(), F_OK), 0);
    rmdir(dir);
}
