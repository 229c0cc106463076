/* semihost.c — Arm semihosting through BKPT 0xAB: SYS_OPEN, SYS_CLOSE, SYS_WRITE0, SYS_WRITE,
 * SYS_READ, SYS_GET_CMDLINE, SYS_TIME and SYS_EXIT_EXTENDED (Arm, "Semihosting for AArch32 and
 * AArch64", 2.0). */
#include "semihost.h"

#include <string.h>

enum {
    SYS_OPEN = 0x01, SYS_CLOSE = 0x02, SYS_WRITE0 = 0x04, SYS_WRITE = 0x05, SYS_READ = 0x06,
    SYS_TIME = 0x11, SYS_GET_CMDLINE = 0x15, SYS_EXIT_EXTENDED = 0x20
};
enum { ADP_STOPPED_APPLICATION_EXIT = 0x20026 };

static uint32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void semihost_write(const char *s)
{
    (void)semihost_call(SYS_WRITE0, s);
}

void semihost_format_hex(char buf[9], uint32_t value)
{
    for (int i = 7; i >= 0; --i) {
        buf[i] = "0123456789abcdef"[value & 0xFu];
        value >>= 4;
    }
    buf[8] = '\0';
}

const char *semihost_format_u32(char buf[11], uint32_t value)
{
    int i = 10;
    buf[i] = '\0';
    do {
        buf[--i] = (char)('0' + (value % 10u));
        value /= 10u;
    } while (value != 0u && i > 0);
    return &buf[i];
}

void semihost_write_hex(uint32_t value)
{
    char buf[9];
    semihost_format_hex(buf, value);
    semihost_write(buf);
}

void semihost_write_u32(uint32_t value)
{
    char buf[11];
    semihost_write(semihost_format_u32(buf, value));
}

void semihost_exit(int status)
{
    const uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    for (;;) {
    }
}

int semihost_cmdline(char *buf, size_t cap)
{
    if (cap < 2u || cap > 0x7FFFFFFFu) {
        return -1;
    }
    /* The block: the buffer's address and its size; the host writes the line and sets the
     * size to the line's length (without the NUL). */
    uint32_t block[2] = {(uint32_t)(uintptr_t)buf, (uint32_t)cap};
    if (semihost_call(SYS_GET_CMDLINE, block) != 0u || block[1] >= cap) {
        return -1;
    }
    buf[block[1]] = '\0';
    return (int)block[1];
}

uint32_t semihost_time_s(void)
{
    return semihost_call(SYS_TIME, NULL);
}

int32_t semihost_open(const char *name, uint32_t mode)
{
    const uint32_t block[3] = {(uint32_t)(uintptr_t)name, mode, (uint32_t)strlen(name)};
    return (int32_t)semihost_call(SYS_OPEN, block);
}

bool semihost_read(int32_t fd, void *buf, uint32_t len)
{
    const uint32_t block[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)buf, len};
    return semihost_call(SYS_READ, block) == 0u; /* the bytes not read */
}

bool semihost_write_file(int32_t fd, const void *buf, uint32_t len)
{
    const uint32_t block[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)buf, len};
    return semihost_call(SYS_WRITE, block) == 0u; /* the bytes not written */
}

void semihost_close(int32_t fd)
{
    const uint32_t block[1] = {(uint32_t)fd};
    (void)semihost_call(SYS_CLOSE, block);
}
