/*
 * link_session.c — firmware in the loop: a host program that starts QEMU with the controller
 * image, speaks the serial link (explore/link.h, docs/LINK.md) to it over the emulated UART0 and
 * checks every answer. Built for the host with the host compiler (tests/target/CMakeLists.txt),
 * from the same link library and core sources the firmware is built from.
 *
 *     link_session --qemu QEMU --machine M --cpu C --image ELF --scenario NAME
 *                  --expect-cpu N --expect-hz HZ [--append TEXT] [--icount]
 *
 * --icount runs QEMU with -icount shift=0 (one instruction = 1 ns of virtual time): the
 * controller's clock is then exact, and each step's step_ticks must be at least one tick.
 * QEMU connects UART0 and its monitor to two unix sockets this program listens on, and writes
 * the image's semihosting output to a file, printed at the end. Every QEMU run is bounded by
 * `timeout`, every wait here by a deadline. Scenarios:
 *
 *   session   HELLO at start and again a second later; a FRAME before any CONFIG gets a
 *             LINK_STEP_REFUSED stop; a CONFIG explorer_init refuses and one that does not decode
 *             each get a TEXT and no STATUS; a good CONFIG gets a STATUS and ends the HELLOs; 30
 *             FRAMEs get one CMD each (seq, utime echoed, step_ticks > 0), a STATUS going first
 *             exactly when it is due (every 10 frames stepped, and when the state changed); then a
 *             packet with a bad CRC and one of another version are refused without an answer, a
 *             FRAME whose payload does not decode gets a LINK_STEP_BAD_FRAME stop, a TEXT sent to
 *             the controller gets a TEXT, a repeated frame gets a LINK_STEP_REFUSED stop, and the
 *             next STATUS counts all of these; a CONFIG explorer_init refuses then ends the session
 *             (HELLO again, FRAMEs refused) and a good one starts a fresh explorer; finally the
 *             stack's paint, read through the QEMU monitor, says how much of the 4 KiB stack the
 *             session used.
 *   watchdog  no stop before the first FRAME; after three FRAMEs, silence: one LINK_STEP_WATCHDOG
 *             stop (the last frame's seq and utime, v = ω = 0) per watchdog period, counted in the
 *             next STATUS; a FRAME restarts the period.
 *   assert    (the fault test image, --append assert_notice) the application's HELLO, then the
 *             assertion's TEXT, then the exit with PORT_FAULT_ASSERT (15).
 *
 * Exit status 0 when every check held; 1 with a "link_session: FAIL" line naming the first that
 * did not; 2 on bad usage.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "explore/explorer.h"
#include "explore/link.h"

/* The controller's stack (controller.ld, cortex_m.h). */
#define STACK_BOTTOM 0x20000000u
#define STACK_BYTES 4096u
#define STACK_GUARD 0x57ACC0DEu
#define STACK_PAINT 0xA5A5A5A5u

/* The application's defaults (firmware/app: app_default_def). */
#define WATCHDOG_MS 2000u
#define STATUS_EVERY 10u

#define FRAMES 30u

static struct {
    const char *qemu, *machine, *cpu, *image, *scenario, *append;
    long expect_cpu, expect_hz;
    bool icount;
} opt = {NULL, NULL, NULL, NULL, NULL, NULL, -1, -1, false};

static char dir[64];
static char link_path[96], mon_path[96], console_path[96];
static int link_listen = -1, mon_listen = -1, link_fd = -1, mon_fd = -1;
static pid_t qemu_pid = -1;

static link_rx_t rx;
static link_packet_t pkt;
static uint32_t tx_seq;        /* our next packet's seq */
static uint32_t rx_seq;        /* the controller's next packet's seq */
static uint32_t good_sent;     /* good packets we sent (what the controller's rx.packets counts) */
static uint32_t cmds_got;      /* CMD packets received */
static bool configured;        /* a CONFIG was accepted: a HELLO now is an error */

void explore_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "link_session: core assertion %s at %s:%d\n", expr, file, line);
    abort();
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static void print_console(void)
{
    FILE *f = fopen(console_path, "r");
    if (f == NULL) {
        return;
    }
    char line[512];
    printf("--- the controller's console (semihosting) ---\n");
    while (fgets(line, sizeof line, f) != NULL) {
        fputs(line, stdout);
    }
    printf("---\n");
    fclose(f);
}

static void cleanup(void)
{
    if (qemu_pid > 0) {
        kill(qemu_pid, SIGTERM);
        (void)waitpid(qemu_pid, NULL, 0);
        qemu_pid = -1;
    }
    if (dir[0] != '\0') {
        unlink(link_path);
        unlink(mon_path);
        unlink(console_path);
        rmdir(dir);
    }
}

__attribute__((noreturn, format(printf, 2, 3))) static void fail(int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("link_session: FAIL (%s, link_session.c:%d): ", opt.scenario, line);
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    fflush(stdout);
    if (qemu_pid > 0) {
        kill(qemu_pid, SIGTERM);
        (void)waitpid(qemu_pid, NULL, 0);
        qemu_pid = -1;
    }
    print_console();
    cleanup();
    exit(1);
}

#define CHECK(cond, ...)                \
    do {                                \
        if (!(cond)) {                  \
            fail(__LINE__, __VA_ARGS__); \
        }                               \
    } while (0)

/* ---- sockets and QEMU ------------------------------------------------------------------- */

static int listen_unix(const char *path)
{
    int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    CHECK(fd >= 0, "socket: %s", strerror(errno));
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    CHECK(strlen(path) < sizeof a.sun_path, "socket path too long: %s", path);
    strcpy(a.sun_path, path);
    CHECK(bind(fd, (struct sockaddr *)&a, sizeof a) == 0, "bind %s: %s", path, strerror(errno));
    CHECK(listen(fd, 1) == 0, "listen: %s", strerror(errno));
    return fd;
}

static int accept_within(int lfd, double timeout_s, const char *what)
{
    struct pollfd p = {lfd, POLLIN, 0};
    const int r = poll(&p, 1, (int)(timeout_s * 1000.0));
    CHECK(r == 1, "QEMU did not connect its %s within %.0f s", what, timeout_s);
    const int fd = accept(lfd, NULL, NULL);
    CHECK(fd >= 0, "accept: %s", strerror(errno));
    return fd;
}

static void start_qemu(void)
{
    char link_opt[160], mon_opt[160], console_opt[160];
    snprintf(link_opt, sizeof link_opt, "socket,id=link,path=%s", link_path);
    snprintf(mon_opt, sizeof mon_opt, "socket,id=mon,path=%s", mon_path);
    snprintf(console_opt, sizeof console_opt, "file,id=console,path=%s", console_path);
    const char *argv[40];
    int n = 0;
    argv[n++] = "timeout";
    argv[n++] = "--kill-after=5";
    argv[n++] = "120";
    argv[n++] = opt.qemu;
    argv[n++] = "-M";
    argv[n++] = opt.machine;
    argv[n++] = "-cpu";
    argv[n++] = opt.cpu;
    argv[n++] = "-display";
    argv[n++] = "none";
    argv[n++] = "-nodefaults";
    argv[n++] = "-chardev";
    argv[n++] = link_opt;
    argv[n++] = "-serial";
    argv[n++] = "chardev:link";
    argv[n++] = "-chardev";
    argv[n++] = mon_opt;
    argv[n++] = "-mon";
    argv[n++] = "chardev=mon,mode=readline";
    argv[n++] = "-chardev";
    argv[n++] = console_opt;
    argv[n++] = "-semihosting-config";
    argv[n++] = "enable=on,target=native,chardev=console";
    argv[n++] = "-kernel";
    argv[n++] = opt.image;
    if (opt.append != NULL) {
        argv[n++] = "-append";
        argv[n++] = opt.append;
    }
    if (opt.icount) {
        argv[n++] = "-icount";
        argv[n++] = "shift=0";
    }
    argv[n] = NULL;
    printf("link_session: %s", argv[0]);
    for (int k = 1; k < n; ++k) {
        printf(" %s", argv[k]);
    }
    printf("\n");
    fflush(stdout);
    qemu_pid = fork();
    CHECK(qemu_pid >= 0, "fork: %s", strerror(errno));
    if (qemu_pid == 0) {
        execvp(argv[0], (char *const *)argv);
        _exit(127);
    }
    link_fd = accept_within(link_listen, 20.0, "UART");
    mon_fd = accept_within(mon_listen, 20.0, "monitor");
}

/* QEMU's exit status (waiting at most timeout_s), or -1 when it does not exit in time. */
static int wait_qemu(double timeout_s)
{
    const double end = now_s() + timeout_s;
    while (now_s() < end) {
        int status = 0;
        const pid_t r = waitpid(qemu_pid, &status, WNOHANG);
        if (r == qemu_pid) {
            qemu_pid = -1;
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }
        struct timespec t = {0, 20000000};
        nanosleep(&t, NULL);
    }
    return -1;
}

/* ---- the monitor ------------------------------------------------------------------------ */

static char mon_buf[65536];

/* Read from the monitor until its prompt, into mon_buf. */
static void monitor_read_prompt(void)
{
    size_t len = 0;
    const double end = now_s() + 10.0;
    mon_buf[0] = '\0';
    while (strstr(mon_buf, "(qemu) ") == NULL) {
        const double left = end - now_s();
        CHECK(left > 0.0, "the QEMU monitor gave no prompt");
        struct pollfd p = {mon_fd, POLLIN, 0};
        if (poll(&p, 1, (int)(left * 1000.0) + 1) != 1) {
            continue;
        }
        CHECK(len + 1 < sizeof mon_buf, "the QEMU monitor said too much");
        const ssize_t r = read(mon_fd, mon_buf + len, sizeof mon_buf - 1 - len);
        CHECK(r > 0, "the QEMU monitor closed");
        len += (size_t)r;
        mon_buf[len] = '\0';
    }
}

static void monitor_command(const char *cmd)
{
    CHECK(write(mon_fd, cmd, strlen(cmd)) == (ssize_t)strlen(cmd), "monitor write");
    CHECK(write(mon_fd, "\n", 1) == 1, "monitor write");
    monitor_read_prompt();
}

/* The stack's words through the monitor's xp; prints and checks its use. */
static void check_stack(void)
{
    monitor_read_prompt(); /* the banner */
    char cmd[64];
    snprintf(cmd, sizeof cmd, "xp /%uxw 0x%08x", STACK_BYTES / 4u, STACK_BOTTOM);
    monitor_command(cmd);
    static uint32_t words[STACK_BYTES / 4u];
    bool seen[STACK_BYTES / 4u];
    memset(seen, 0, sizeof seen);
    for (char *line = mon_buf; line != NULL; line = strchr(line + 1, '\n')) {
        unsigned long long addr = 0;
        unsigned w[4];
        const char *at = strstr(line, "00000000200");
        if (at == NULL || sscanf(at, "%llx: 0x%x 0x%x 0x%x 0x%x", &addr, &w[0], &w[1], &w[2], &w[3]) != 5) {
            continue;
        }
        for (unsigned k = 0; k < 4u; ++k) {
            const unsigned long long a = addr + 4u * k;
            if (a >= STACK_BOTTOM && a < STACK_BOTTOM + STACK_BYTES) {
                words[(a - STACK_BOTTOM) / 4u] = w[k];
                seen[(a - STACK_BOTTOM) / 4u] = true;
            }
        }
    }
    for (unsigned k = 0; k < STACK_BYTES / 4u; ++k) {
        CHECK(seen[k], "the monitor did not show the stack word at 0x%08x", STACK_BOTTOM + 4u * k);
    }
    CHECK(words[0] == STACK_GUARD, "the stack guard is 0x%08x, not 0x%08x", words[0], STACK_GUARD);
    unsigned k = 1;
    while (k < STACK_BYTES / 4u && words[k] == STACK_PAINT) {
        ++k;
    }
    const unsigned used = STACK_BYTES - 4u * k;
    printf("link_session: stack: %u of %u bytes used (the paint read through the QEMU monitor)\n",
           used, STACK_BYTES);
    CHECK(used > 0u && used < STACK_BYTES - 256u, "the stack used %u of %u bytes", used, STACK_BYTES);
}

static void quit_qemu(int want_status)
{
    CHECK(write(mon_fd, "quit\n", 5) == 5, "monitor write");
    const int st = wait_qemu(15.0);
    CHECK(st == want_status, "QEMU exited with status %d, not %d", st, want_status);
}

/* ---- packets ---------------------------------------------------------------------------- */

static uint8_t wire[LINK_MAX_WIRE];
static uint8_t payload[LINK_MAX_PAYLOAD];

static void write_all(const uint8_t *b, size_t n)
{
    while (n > 0u) {
        const ssize_t w = write(link_fd, b, n);
        CHECK(w > 0, "writing to the UART: %s", w < 0 ? strerror(errno) : "closed");
        b += w;
        n -= (size_t)w;
    }
}

static void send_packet(uint8_t type, const uint8_t *p, size_t len)
{
    const size_t n = link_packet_encode(type, tx_seq++, p, (uint16_t)len, wire, sizeof wire);
    CHECK(n > 0u, "link_packet_encode");
    write_all(wire, n);
    good_sent++;
}

/* A packet built by hand (docs/LINK.md, Packets), with its version and CRC as given: how a
 * damaged or foreign packet looks on the line. */
static void send_raw(uint8_t version, uint8_t type, const uint8_t *p, uint16_t len, uint32_t crc_xor)
{
    static uint8_t raw[LINK_MAX_PACKET];
    const uint32_t seq = tx_seq++;
    raw[0] = version;
    raw[1] = type;
    for (unsigned k = 0; k < 4u; ++k) {
        raw[2 + k] = (uint8_t)(seq >> (8u * k));
    }
    raw[6] = (uint8_t)len;
    raw[7] = (uint8_t)(len >> 8);
    memcpy(raw + 8, p, len);
    const uint32_t crc = link_crc32(0, raw, 8u + len) ^ crc_xor;
    for (unsigned k = 0; k < 4u; ++k) {
        raw[8u + len + k] = (uint8_t)(crc >> (8u * k));
    }
    const size_t n = link_cobs_encode(raw, 12u + len, wire, sizeof wire - 1u);
    CHECK(n > 0u, "link_cobs_encode");
    wire[n] = 0x00;
    write_all(wire, n + 1u);
}

static uint8_t inbuf[4096];
static size_t in_len, in_pos;

/* The controller's next packet into pkt: 1, or 0 when none came within timeout_s, or -1 when the
 * link closed. Its seq must be the next of the controller's; a damaged one fails the test. */
static int recv_packet(double timeout_s)
{
    const double end = now_s() + timeout_s;
    for (;;) {
        while (in_pos < in_len) {
            const int r = link_rx_byte(&rx, inbuf[in_pos++], &pkt);
            if (r == (int)LINK_OK) {
                CHECK(pkt.seq == rx_seq, "the controller's packet has seq %u, not %u", pkt.seq, rx_seq);
                rx_seq++;
                return 1;
            }
            CHECK(r < 0, "the controller sent a packet the receiver refused (%s)",
                  link_error_name((link_error_t)r));
        }
        const double left = end - now_s();
        if (left <= 0.0) {
            return 0;
        }
        struct pollfd p = {link_fd, POLLIN, 0};
        if (poll(&p, 1, (int)(left * 1000.0) + 1) != 1) {
            continue;
        }
        const ssize_t r = read(link_fd, inbuf, sizeof inbuf);
        if (r <= 0) {
            return -1;
        }
        in_len = (size_t)r;
        in_pos = 0;
    }
}

static const char *type_name(uint8_t t)
{
    switch (t) {
    case LINK_TYPE_FRAME: return "FRAME";
    case LINK_TYPE_CMD: return "CMD";
    case LINK_TYPE_STATUS: return "STATUS";
    case LINK_TYPE_HELLO: return "HELLO";
    case LINK_TYPE_TEXT: return "TEXT";
    case LINK_TYPE_CONFIG: return "CONFIG";
    case LINK_TYPE_CONTROL: return "CONTROL";
    default: return "?";
    }
}

/* The next packet, which must come within timeout_s; HELLOs are skipped (and counted) until a
 * CONFIG has been accepted, and are an error after. */
static uint32_t hellos_skipped;
static void expect_packet(double timeout_s, const char *waiting_for)
{
    for (;;) {
        const int r = recv_packet(timeout_s);
        CHECK(r != 0, "no packet within %.1f s (waiting for %s)", timeout_s, waiting_for);
        CHECK(r > 0, "the link closed (waiting for %s)", waiting_for);
        if (pkt.type == LINK_TYPE_HELLO) {
            CHECK(!configured, "a HELLO after the CONFIG was accepted");
            hellos_skipped++;
            continue;
        }
        if (pkt.type == LINK_TYPE_CMD) {
            cmds_got++;
        }
        return;
    }
}

static void expect_silence(double s, const char *why)
{
    const int r = recv_packet(s);
    CHECK(r == 0, "a %s packet came in %.1f s of silence (%s)", r > 0 ? type_name(pkt.type) : "closed",
          s, why);
}

static void get_cmd(link_cmd_t *c)
{
    CHECK(pkt.type == LINK_TYPE_CMD, "a %s, not a CMD", type_name(pkt.type));
    CHECK(link_cmd_get(pkt.payload, pkt.length, c) == LINK_OK, "a CMD that does not decode");
}

static void get_status(link_status_t *s)
{
    CHECK(pkt.type == LINK_TYPE_STATUS, "a %s, not a STATUS", type_name(pkt.type));
    CHECK(link_status_get(pkt.payload, pkt.length, s) == LINK_OK, "a STATUS that does not decode");
}

static const char *get_text(void)
{
    static char text[LINK_MAX_PAYLOAD + 1];
    CHECK(pkt.type == LINK_TYPE_TEXT, "a %s, not a TEXT", type_name(pkt.type));
    memcpy(text, pkt.payload, pkt.length);
    text[pkt.length] = '\0';
    printf("link_session: TEXT \"%s\"\n", text);
    return text;
}

static void expect_hello(double timeout_s)
{
    const int r = recv_packet(timeout_s);
    CHECK(r == 1, "no HELLO within %.1f s", timeout_s);
    CHECK(pkt.type == LINK_TYPE_HELLO, "a %s, not a HELLO", type_name(pkt.type));
    link_hello_t h;
    CHECK(link_hello_get(pkt.payload, pkt.length, &h) == LINK_OK, "a HELLO that does not decode");
    CHECK(h.version == LINK_VERSION, "HELLO version %u", h.version);
    CHECK((long)h.cpu == opt.expect_cpu, "HELLO cpu %u, not %ld", h.cpu, opt.expect_cpu);
    CHECK((long)h.clock_hz == opt.expect_hz, "HELLO clock %u Hz, not %ld", h.clock_hz, opt.expect_hz);
    CHECK(h.state_bytes == sizeof(explorer_t), "HELLO state %u bytes, not %zu", h.state_bytes,
          sizeof(explorer_t));
    CHECK(h.watchdog_ms == WATCHDOG_MS, "HELLO watchdog %u ms", h.watchdog_ms);
}

static void make_frame(uint32_t k, sensor_frame_t *f)
{
    memset(f, 0, sizeof *f);
    f->seq = k;
    f->utime = (int64_t)k * 100000;
    f->range_count = 16;
    f->range_max_mm = 4000;
    for (unsigned b = 0; b < f->range_count; ++b) {
        f->range_mm[b] = 4000;
    }
}

static void send_frame(const sensor_frame_t *f)
{
    const size_t n = link_frame_put(f, payload, sizeof payload);
    CHECK(n > 0u, "link_frame_put");
    send_packet(LINK_TYPE_FRAME, payload, n);
}

static void send_config(const explorer_def_t *d)
{
    const size_t n = link_config_put(d, payload, sizeof payload);
    CHECK(n > 0u, "link_config_put");
    send_packet(LINK_TYPE_CONFIG, payload, n);
}

/* The explorer's view the test keeps, to say when a STATUS is due (app.c's rule). */
static struct {
    uint8_t state;
    uint32_t since_status; /* frames stepped since the last STATUS */
    uint32_t stepped;      /* frames stepped */
    uint32_t frames_in;    /* FRAME packets that decoded */
    link_status_t last_status;
    bool got_status;
    uint64_t step_ticks;   /* the CMDs' step_ticks, summed */
} ex;

/* Send frame k and check its answer: a STATUS first exactly when due, then the CMD. */
static void step_frame(uint32_t k, link_step_result_t want)
{
    sensor_frame_t f;
    make_frame(k, &f);
    send_frame(&f);
    ex.frames_in++;
    const uint32_t cmds_before = cmds_got;
    expect_packet(5.0, "the answer to a FRAME");
    link_status_t st;
    bool status = false;
    if (pkt.type == LINK_TYPE_STATUS) {
        get_status(&st);
        status = true;
        expect_packet(5.0, "the CMD after a STATUS");
    }
    link_cmd_t c;
    get_cmd(&c);
    CHECK(c.result == (uint8_t)want, "frame %u: result %u, not %u", k, c.result, (unsigned)want);
    CHECK(c.cmd.seq == k, "frame %u answered with seq %u", k, c.cmd.seq);
    CHECK(c.utime == f.utime, "frame %u: utime %lld echoed as %lld", k, (long long)f.utime,
          (long long)c.utime);
    CHECK(c.work < (1u << 9), "frame %u: work 0x%x has unknown bits", k, c.work);
    if (want == LINK_STEP_OK) {
        ex.stepped++;
        ex.since_status++;
        /* Exact under -icount; without it the clock can stand still while the host delays
         * QEMU's timer (clock.c), so a step may measure 0 ticks. */
        CHECK(!opt.icount || c.step_ticks > 0u, "frame %u: step_ticks 0", k);
        ex.step_ticks += c.step_ticks;
    } else {
        CHECK(c.cmd.v_mm_s == 0 && c.cmd.omega_bam_s == 0, "frame %u: a refusal that is not a stop", k);
    }
    const bool due = ex.since_status >= STATUS_EVERY || c.cmd.state != ex.state;
    CHECK(status == due, "frame %u: a STATUS %s (%u frames since the last, state %u -> %u)", k,
          status ? "that was not due" : "was due but did not come", ex.since_status, ex.state,
          c.cmd.state);
    if (status) {
        CHECK(st.state == c.cmd.state, "frame %u: STATUS state %u, CMD state %u", k, st.state, c.cmd.state);
        CHECK(st.counters.frames == ex.stepped, "frame %u: STATUS counts %u frames, not %u", k,
              st.counters.frames, ex.stepped);
        CHECK(st.controller.frames_in == ex.frames_in, "frame %u: STATUS frames_in %u, not %u", k,
              st.controller.frames_in, ex.frames_in);
        CHECK(st.controller.commands_out == cmds_before, "frame %u: STATUS commands_out %u, not %u", k,
              st.controller.commands_out, cmds_before);
        CHECK(st.controller.rx.packets == good_sent, "frame %u: STATUS rx.packets %u, not %u", k,
              st.controller.rx.packets, good_sent);
        ex.since_status = 0;
        ex.last_status = st;
        ex.got_status = true;
    }
    ex.state = c.cmd.state;
}

static void configure(void)
{
    explorer_def_t d = explorer_default_def();
    send_config(&d);
    expect_packet(5.0, "the STATUS of an accepted CONFIG");
    link_status_t st;
    get_status(&st);
    configured = true;
    CHECK(st.state == EXPLORER_STATE_IDLE && st.seq == -1 && st.utime == 0 && st.mode == 0 &&
              st.search_target == -1 && st.counters.frames == 0,
          "the first STATUS is not that of a fresh explorer (state %u, seq %lld)", st.state,
          (long long)st.seq);
    CHECK(st.controller.frames_in == ex.frames_in, "STATUS frames_in %u, not %u",
          st.controller.frames_in, ex.frames_in);
    ex.state = st.state;
    ex.since_status = 0;
}

/* ---- scenarios -------------------------------------------------------------------------- */

static void scenario_session(void)
{
    expect_hello(5.0);
    const double t_hello = now_s();
    expect_hello(3.0);
    const double dt = now_s() - t_hello;
    printf("link_session: HELLO again after %.2f s\n", dt);
    CHECK(dt > 0.5 && dt < 2.0, "the second HELLO came %.2f s after the first, not about 1 s", dt);

    /* Before any CONFIG: a frame gets a refusal. */
    sensor_frame_t f;
    make_frame(7, &f);
    send_frame(&f);
    ex.frames_in++;
    expect_packet(5.0, "the answer to a FRAME before the CONFIG");
    link_cmd_t c;
    get_cmd(&c);
    CHECK(c.result == LINK_STEP_REFUSED && c.cmd.seq == 7 && c.utime == 700000 && c.cmd.v_mm_s == 0 &&
              c.cmd.omega_bam_s == 0 && c.cmd.state == EXPLORER_STATE_IDLE && c.step_ticks == 0,
          "a FRAME before the CONFIG: result %u seq %u state %u", c.result, c.cmd.seq, c.cmd.state);

    /* A CONFIG explorer_init refuses, then one that does not decode: a TEXT each. */
    explorer_def_t bad = explorer_default_def();
    bad.robot_radius_mm = 1;
    send_config(&bad);
    expect_packet(5.0, "the TEXT of a refused CONFIG");
    CHECK(strstr(get_text(), "CONFIG refused") != NULL, "the TEXT does not say the CONFIG was refused");
    const uint8_t three[3] = {1, 2, 3};
    send_packet(LINK_TYPE_CONFIG, three, sizeof three);
    expect_packet(5.0, "the TEXT of a CONFIG that does not decode");
    const char *t = get_text();
    CHECK(strstr(t, "CONFIG refused") != NULL && strstr(t, "3 bytes") != NULL,
          "the TEXT does not say why the CONFIG was refused");

    configure();
    printf("link_session: %u HELLO(s) before the CONFIG was accepted\n", hellos_skipped + 2u);

    for (uint32_t k = 1; k <= FRAMES; ++k) {
        step_frame(k, LINK_STEP_OK);
    }
    CHECK(ex.got_status, "no STATUS in %u frames", FRAMES);
    printf("link_session: %u frames, each answered by its CMD, STATUS when due (state now %u); "
           "%llu ticks in explorer_step%s\n",
           FRAMES, ex.state, (unsigned long long)ex.step_ticks,
           opt.icount ? " (-icount shift=0: ticks x 10^9 / hz instructions)" : "");

    /* Damage: a bad CRC, another version (no answer); a FRAME that does not decode (a stop,
     * seq 0); a TEXT sent to the controller (a TEXT); a repeated frame (the explorer refuses). */
    sensor_frame_t g;
    make_frame(FRAMES + 1u, &g);
    const size_t n = link_frame_put(&g, payload, sizeof payload);
    send_raw(LINK_VERSION, LINK_TYPE_FRAME, payload, (uint16_t)n, 0x00000001u);
    send_raw(LINK_VERSION + 1u, LINK_TYPE_FRAME, payload, (uint16_t)n, 0u);
    expect_silence(0.5, "damaged packets are not answered");
    send_packet(LINK_TYPE_FRAME, payload, 5);
    expect_packet(5.0, "the stop answering a FRAME that does not decode");
    get_cmd(&c);
    CHECK(c.result == LINK_STEP_BAD_FRAME && c.cmd.seq == 0 && c.utime == 0 && c.cmd.v_mm_s == 0 &&
              c.cmd.omega_bam_s == 0 && c.cmd.state == ex.state,
          "a bad FRAME: result %u seq %u", c.result, c.cmd.seq);
    const char hi[] = "hello controller";
    send_packet(LINK_TYPE_TEXT, (const uint8_t *)hi, sizeof hi - 1u);
    expect_packet(5.0, "the TEXT refusing a TEXT");
    CHECK(strstr(get_text(), "refused a TEXT packet") != NULL, "the TEXT does not refuse the TEXT");
    step_frame(FRAMES, LINK_STEP_REFUSED); /* its seq again */

    ex.got_status = false;
    for (uint32_t k = FRAMES + 1u; !ex.got_status; ++k) {
        CHECK(k <= FRAMES + STATUS_EVERY + 1u, "no STATUS in %u frames", STATUS_EVERY + 1u);
        step_frame(k, LINK_STEP_OK);
    }
    const link_controller_stats_t *cs = &ex.last_status.controller;
    printf("link_session: controller: frames_in %u commands_out %u bad_frames %u watchdog_stops %u; "
           "rx: packets %u refused %u (crc %u, version %u) gaps %u lost %u; frames_rejected %u\n",
           cs->frames_in, cs->commands_out, cs->bad_frames, cs->watchdog_stops, cs->rx.packets,
           cs->rx.refused, cs->rx.refused_by[LINK_ERR_CRC], cs->rx.refused_by[LINK_ERR_VERSION],
           cs->rx.gaps, cs->rx.lost, ex.last_status.counters.frames_rejected);
    CHECK(cs->rx.refused == 2u && cs->rx.refused_by[LINK_ERR_CRC] == 1u &&
              cs->rx.refused_by[LINK_ERR_VERSION] == 1u,
          "the damaged packets are not counted by reason");
    CHECK(cs->rx.gaps == 1u && cs->rx.lost == 2u,
          "the two packets refused in a row are not one gap of 2 lost (gaps %u, lost %u)", cs->rx.gaps,
          cs->rx.lost);
    CHECK(cs->bad_frames == 1u, "bad_frames %u, not 1", cs->bad_frames);
    CHECK(cs->watchdog_stops == 0u, "watchdog stops in a busy session");
    CHECK(ex.last_status.counters.frames_rejected == 1u, "the explorer's frames_rejected is %u, not 1",
          ex.last_status.counters.frames_rejected);

    /* A CONFIG that explorer_init refuses ends the running session: HELLOs again, frames get
     * refusals; a good CONFIG then starts a fresh explorer. */
    send_config(&bad);
    expect_packet(5.0, "the TEXT of a refused CONFIG in a running session");
    CHECK(strstr(get_text(), "CONFIG refused") != NULL, "the TEXT does not say the CONFIG was refused");
    configured = false;
    expect_hello(3.0);
    make_frame(FRAMES + 100u, &f);
    send_frame(&f);
    ex.frames_in++;
    expect_packet(5.0, "the answer to a FRAME after the session ended");
    get_cmd(&c);
    CHECK(c.result == LINK_STEP_REFUSED && c.cmd.seq == f.seq && c.cmd.state == EXPLORER_STATE_IDLE,
          "a FRAME after the session ended: result %u seq %u state %u", c.result, c.cmd.seq, c.cmd.state);
    configure();
    ex.stepped = 0;
    step_frame(1, LINK_STEP_OK);
    printf("link_session: a refused CONFIG ended the session (HELLO again, frames refused); a new "
           "CONFIG started a fresh one\n");

    check_stack();
    quit_qemu(0);
}

static void scenario_watchdog(void)
{
    expect_hello(5.0);
    configure();
    expect_silence(2.0 * WATCHDOG_MS / 1000.0 + 0.5, "no watchdog stop before the first FRAME");
    for (uint32_t k = 1; k <= 3u; ++k) {
        step_frame(k, LINK_STEP_OK);
    }
    double t_last = now_s();
    for (unsigned stop = 1; stop <= 2u; ++stop) {
        expect_packet(WATCHDOG_MS / 1000.0 + 2.0, "a watchdog stop");
        const double dt = now_s() - t_last;
        t_last = now_s();
        link_cmd_t c;
        get_cmd(&c);
        printf("link_session: watchdog stop %u after %.2f s of silence\n", stop, dt);
        CHECK(c.result == LINK_STEP_WATCHDOG, "result %u, not a watchdog stop", c.result);
        CHECK(c.cmd.seq == 3u && c.utime == 300000 && c.cmd.v_mm_s == 0 && c.cmd.omega_bam_s == 0 &&
                  c.step_ticks == 0u && c.cmd.state == ex.state,
              "the watchdog stop: seq %u utime %lld v %d omega %d", c.cmd.seq, (long long)c.utime,
              c.cmd.v_mm_s, c.cmd.omega_bam_s);
        CHECK(dt > 0.9 * WATCHDOG_MS / 1000.0 && dt < 1.5 * WATCHDOG_MS / 1000.0,
              "the watchdog stop came %.2f s after the last packet, not one period (%u ms)", dt,
              WATCHDOG_MS);
    }
    /* Frames again: the stops are counted, and a frame restarts the period. */
    ex.got_status = false;
    uint32_t k = 4;
    for (; !ex.got_status; ++k) {
        CHECK(k <= 4u + STATUS_EVERY, "no STATUS in %u frames", STATUS_EVERY + 1u);
        step_frame(k, LINK_STEP_OK);
    }
    const link_controller_stats_t *cs = &ex.last_status.controller;
    printf("link_session: controller: watchdog_stops %u commands_out %u\n", cs->watchdog_stops,
           cs->commands_out);
    CHECK(cs->watchdog_stops == 2u, "watchdog_stops %u, not 2", cs->watchdog_stops);
    expect_silence(0.6 * WATCHDOG_MS / 1000.0, "a frame restarts the watchdog's period");
    expect_packet(WATCHDOG_MS / 1000.0, "a watchdog stop after the frames stopped again");
    link_cmd_t c;
    get_cmd(&c);
    CHECK(c.result == LINK_STEP_WATCHDOG && c.cmd.seq == k - 1u, "a watchdog stop for frame %u", k - 1u);
    quit_qemu(0);
}

static void scenario_assert(void)
{
    expect_hello(5.0);
    expect_packet(5.0, "the assertion's TEXT");
    const char *t = get_text();
    CHECK(strncmp(t, "assertion failed: fault_test.c:", 31) == 0 && strstr(t, ": one == 3") != NULL,
          "the TEXT is not the assertion's");
    const int st = wait_qemu(15.0);
    CHECK(st == 15, "the image exited with status %d, not 15 (PORT_FAULT_ASSERT)", st);
}

/* ---- main ------------------------------------------------------------------------------- */

static void usage(void)
{
    fprintf(stderr, "usage: link_session --qemu QEMU --machine M --cpu C --image ELF "
                    "--scenario session|watchdog|assert --expect-cpu N --expect-hz HZ "
                    "[--append TEXT] [--icount]\n");
    exit(2);
}

int main(int argc, char **argv)
{
    for (int k = 1; k < argc; ++k) {
        const char *a = argv[k];
        if (strcmp(a, "--icount") == 0) {
            opt.icount = true;
            continue;
        }
        if (k + 1 >= argc) {
            usage();
        }
        const char *v = argv[++k];
        if (strcmp(a, "--qemu") == 0) {
            opt.qemu = v;
        } else if (strcmp(a, "--machine") == 0) {
            opt.machine = v;
        } else if (strcmp(a, "--cpu") == 0) {
            opt.cpu = v;
        } else if (strcmp(a, "--image") == 0) {
            opt.image = v;
        } else if (strcmp(a, "--scenario") == 0) {
            opt.scenario = v;
        } else if (strcmp(a, "--append") == 0) {
            opt.append = v;
        } else if (strcmp(a, "--expect-cpu") == 0) {
            opt.expect_cpu = strtol(v, NULL, 10);
        } else if (strcmp(a, "--expect-hz") == 0) {
            opt.expect_hz = strtol(v, NULL, 10);
        } else {
            usage();
        }
    }
    if (opt.qemu == NULL || opt.machine == NULL || opt.cpu == NULL || opt.image == NULL ||
        opt.scenario == NULL || opt.expect_cpu < 0 || opt.expect_hz <= 0) {
        usage();
    }
    void (*run)(void) = NULL;
    if (strcmp(opt.scenario, "session") == 0) {
        run = scenario_session;
    } else if (strcmp(opt.scenario, "watchdog") == 0) {
        run = scenario_watchdog;
    } else if (strcmp(opt.scenario, "assert") == 0) {
        run = scenario_assert;
    } else {
        usage();
    }
    signal(SIGPIPE, SIG_IGN);
    strcpy(dir, "/tmp/explore-fil-XXXXXX"); /* short: unix socket paths are limited */
    if (mkdtemp(dir) == NULL) {
        dir[0] = '\0';
        fail(__LINE__, "mkdtemp: %s", strerror(errno));
    }
    snprintf(link_path, sizeof link_path, "%s/uart0.sock", dir);
    snprintf(mon_path, sizeof mon_path, "%s/monitor.sock", dir);
    snprintf(console_path, sizeof console_path, "%s/console.log", dir);
    link_listen = listen_unix(link_path);
    mon_listen = listen_unix(mon_path);
    link_rx_init(&rx);
    start_qemu();
    run();
    print_console();
    printf("link_session: %s: every check held\n", opt.scenario);
    cleanup();
    return 0;
}
