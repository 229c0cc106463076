/*
 * semihost.h — the few Arm semihosting calls the Cortex-M images use (QEMU with
 * -semihosting-config enable=on,target=native): write a string, end with an exit status, and,
 * for the test images, read the command line (-append) and the host's time.
 *
 * Semihosting is the report channel of the emulated controller (and of a controller under a
 * debugger): without a debugger attached, BKPT 0xAB is itself a fault.
 */
#ifndef EXPLORE_SEMIHOST_H
#define EXPLORE_SEMIHOST_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/// Write a NUL-terminated string to the host's console.
void semihost_write(const char *s);

/// Write `value` as 8 hex digits.
void semihost_write_hex(uint32_t value);

/// Write `value` in decimal.
void semihost_write_u32(uint32_t value);

/// The digits semihost_write_hex writes: 8 hex digits and a NUL into `buf`. Also for text
/// built without the C library's formatting (the fault report).
void semihost_format_hex(char buf[9], uint32_t value);

/// The digits semihost_write_u32 writes: the decimal digits and a NUL at the end of `buf`; where
/// they start in it.
const char *semihost_format_u32(char buf[11], uint32_t value);

/// End the program with `status` (0 = success), passed through as QEMU's exit status.
__attribute__((noreturn)) void semihost_exit(int status);

/// The command line (under QEMU: the image's file name, a space, then -append's text) into
/// `buf`, NUL-terminated. Its length, or -1 when the host gives none or it does not fit `cap`.
int semihost_cmdline(char *buf, size_t cap);

/// The host's clock: seconds since 1970.
uint32_t semihost_time_s(void);

/// Files on the host, for the test and benchmark images. Modes of semihost_open (ISO C fopen's):
#define SEMIHOST_OPEN_RB 1u          ///< "rb"
#define SEMIHOST_OPEN_WB 5u          ///< "wb"

/// Open `name` on the host; a handle, or -1.
int32_t semihost_open(const char *name, uint32_t mode);

/// Read exactly `len` bytes; false at the end of the file or on an error.
bool semihost_read(int32_t fd, void *buf, uint32_t len);

/// Write all `len` bytes; false on an error.
bool semihost_write_file(int32_t fd, const void *buf, uint32_t len);

/// Close a handle of semihost_open.
void semihost_close(int32_t fd);

#endif /* EXPLORE_SEMIHOST_H */
