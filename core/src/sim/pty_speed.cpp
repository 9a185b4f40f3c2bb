// termios2 speed access (pty_speed.hpp).
#include "pty_speed.hpp"

#include <asm/ioctls.h>
#include <asm/termbits.h>

extern "C" int ioctl(int fd, unsigned long request, ...) noexcept;

namespace imuwb::sim::detail {

namespace {

// The POSIX constant for a rate, or BOTHER (the numeric rate is then in c_ospeed).
unsigned int speed_constant(std::uint32_t baud) {
    switch (baud) {
        case 9600:
            return B9600;
        case 19200:
            return B19200;
        case 38400:
            return B38400;
        case 57600:
            return B57600;
        case 115200:
            return B115200;
        case 230400:
            return B230400;
        case 460800:
            return B460800;
        case 921600:
            return B921600;
        default:
            return BOTHER;
    }
}

}  // namespace

std::uint32_t tty_speed(int fd) noexcept {
    struct termios2 t {};
    if (ioctl(fd, TCGETS2, &t) != 0) return 0;
    return t.c_ospeed;
}

bool tty_make_raw(int fd, std::uint32_t baud) noexcept {
    struct termios2 t {};
    if (ioctl(fd, TCGETS2, &t) != 0) return false;
    // cfmakeraw, spelled out for termios2.
    t.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL |
                                        IXON | IXOFF);
    t.c_oflag &= ~static_cast<tcflag_t>(OPOST);
    t.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
    t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS | CBAUD);
    t.c_cflag |= CS8 | CREAD | CLOCAL;
    const unsigned int c = speed_constant(baud);
    t.c_cflag |= c;
    t.c_cflag &= ~static_cast<tcflag_t>(CBAUD << IBSHIFT);  // input speed = output speed
    t.c_ispeed = baud;
    t.c_ospeed = baud;
    t.c_cc[VMIN] = 1;
    t.c_cc[VTIME] = 0;
    return ioctl(fd, TCSETS2, &t) == 0;
}

}  // namespace imuwb::sim::detail
