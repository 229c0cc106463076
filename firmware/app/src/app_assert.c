/*
 * app_assert.c — the core's assertion hook (explore/status.h) for the controller firmware: a
 * broken invariant is a bug, and the controller stops with PORT_FAULT_ASSERT and the line
 * "file:line: expr" (the file without its directories), which also goes to the computer as a
 * TEXT ("assertion failed: file:line: expr") when the application is running. In a file of its
 * own so that a program that brings its own hook (a test) does not pull this one out of the
 * library.
 */
#include <stddef.h>

#include "explore/app.h"
#include "explore/port.h"
#include "explore/status.h"

#define ASSERT_PREFIX "assertion failed: "
static char assert_text[sizeof ASSERT_PREFIX + 160];

static size_t put(size_t n, const char *s)
{
    while (s != NULL && *s != '\0' && n + 1u < sizeof assert_text) {
        assert_text[n++] = *s++;
    }
    return n;
}

void explore_assert_fail(const char *file, int line, const char *expr)
{
    const char *base = file;
    for (const char *c = file; c != NULL && *c != '\0'; ++c) {
        if (*c == '/' || *c == '\\') {
            base = c + 1;
        }
    }
    char num[12];
    size_t d = sizeof num;
    num[--d] = '\0';
    unsigned value = line > 0 ? (unsigned)line : 0u;
    do {
        num[--d] = (char)('0' + (value % 10u));
        value /= 10u;
    } while (value != 0u && d > 0u);
    size_t n = put(0, ASSERT_PREFIX);
    n = put(n, base);
    n = put(n, ":");
    n = put(n, &num[d]);
    n = put(n, ": ");
    n = put(n, expr);
    assert_text[n] = '\0';
    app_fault_notice(assert_text);
    port_fault(PORT_FAULT_ASSERT, assert_text + sizeof ASSERT_PREFIX - 1u);
}
