#pragma once
// Serial speed of a pseudo-terminal as a number of bits per second, through the Linux termios2
// ioctls (TCGETS2 / TCSETS2), so that non-POSIX rates such as 128000 work too. In its own
// translation unit because <asm/termbits.h> cannot be combined with <termios.h>.
#include <cstdint>

namespace imuwb::sim::detail {

// The output speed of the terminal behind `fd` (for a pty master: the slave's), 0 on error.
std::uint32_t tty_speed(int fd) noexcept;
// Puts the terminal in raw 8N1 mode at `baud`; false on error (errno set).
bool tty_make_raw(int fd, std::uint32_t baud) noexcept;

}  // namespace imuwb::sim::detail
