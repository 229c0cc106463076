/*
 * semihost.h — the few Arm semihosting calls the Cortex-M images use (QEMU with
 * -semihosting-config enable=on,target=native): write a string, end with an exit status.
 */
#ifndef EXPLORE_SEMIHOST_H
#define EXPLORE_SEMIHOST_H

#include <stdint.h>

/// Write a NUL-terminated string to the host's console.
void semihost_write(const char *s);

/// Write `value` as 8 hex digits.
void semihost_write_hex(uint32_t value);

/// Write `value` in decimal.
void semihost_write_u32(uint32_t value);

/// End the program with `status` (0 = success), passed through as QEMU's exit status.
__attribute__((noreturn)) void semihost_exit(int status);

#endif /* EXPLORE_SEMIHOST_H */
