/*
 * fault_test.c — the platform's fault handlers, one fault per run: the case is the text QEMU's
 * -append gives (semihosting's command line). Each case prints what the report must say (the
 * faulting instruction's address, the fault address) as "expect pc=0x..." / "expect bfar=0x...",
 * then faults; run_fault_test.cmake checks the exit status, the report line and those values.
 *
 *   usage_udf        an undefined instruction           UsageFault (UNDEFINSTR)   13
 *   usage_div0       an integer division by zero        UsageFault (DIVBYZERO)    13
 *   bus              a load from unmapped memory         BusFault (PRECISERR)      12
 *   memmanage        a jump into execute-never memory    MemManage (IACCVIOL)      11
 *   hard             udf with UsageFault disabled        HardFault (FORCED)        10
 *   nmi              NMI pended by software              NMI                       14
 *   irq              an interrupt nothing handles        HardFault (no handler)    10
 *   stack_guard      the stack guard overwritten          SysTick's check           18
 *   stack_overflow   a stack that runs past the bottom  MemManage, sp outside     18
 *   assert           a core assertion                   explore_assert_fail       15
 *   assert_notice    the same with the application started: its TEXT goes out on the UART
 *                    first (checked by link_session --scenario assert)
 */
#include <stdint.h>
#include <string.h>

#include "cortex_m.h"
#include "explore/app.h"
#include "explore/port.h"
#include "explore/status.h"
#include "semihost.h"

/// Unmapped on QEMU's MPS2 boards (and reserved on the reference part): a load faults.
#define UNMAPPED_ADDRESS 0x5FFFF000u
/// The peripheral region 0x40000000-0x5FFFFFFF is execute-never in the default memory map.
#define XN_ADDRESS 0x40000000u

#define NVIC_ISER0 CORTEX_M_REG(0xE000E100u)
#define NVIC_ISPR0 CORTEX_M_REG(0xE000E200u)
#define UNHANDLED_IRQ 5u

static char cmdline[128];

static void expect(const char *what, uint32_t value)
{
    semihost_write("expect ");
    semihost_write(what);
    semihost_write("=0x");
    semihost_write_hex(value);
    semihost_write("\n");
}

/* The address of a label in the code (Thumb bit cleared). */
#define CODE_ADDRESS(label) ((uint32_t)(uintptr_t)(label) & ~1u)

void fault_test_udf_site(void);
void fault_test_div_site(void);

static void do_udf(void)
{
    expect("pc", CODE_ADDRESS(fault_test_udf_site));
    __asm volatile(".global fault_test_udf_site\n\t"
                   ".thumb_func\n"
                   "fault_test_udf_site:\n\t"
                   "udf #0" ::: "memory");
}

static void do_div0(void)
{
    expect("pc", CODE_ADDRESS(fault_test_div_site));
    __asm volatile("movs r0, #7\n\t"
                   "movs r1, #0\n\t"
                   ".global fault_test_div_site\n\t"
                   ".thumb_func\n"
                   "fault_test_div_site:\n\t"
                   "udiv r2, r0, r1" ::: "r0", "r1", "r2", "memory");
}

static void do_bus(void)
{
    expect("bfar", UNMAPPED_ADDRESS);
    const uint32_t v = CORTEX_M_REG(UNMAPPED_ADDRESS);
    semihost_write("FAIL: the load returned ");
    semihost_write_hex(v);
    semihost_write("\n");
}

static void do_memmanage(void)
{
    expect("pc", XN_ADDRESS);
    void (*jump)(void) = (void (*)(void))(uintptr_t)(XN_ADDRESS | 1u);
    jump();
}

static void do_hard(void)
{
    SCB_SHCSR &= ~SCB_SHCSR_USGFAULTENA;
    __asm volatile("dsb\n\tisb" ::: "memory");
    do_udf();
}

static void do_nmi(void)
{
    SCB_ICSR = SCB_ICSR_NMIPENDSET;
    __asm volatile("dsb\n\tisb" ::: "memory");
}

static void do_irq(void)
{
    NVIC_ISER0 = 1u << UNHANDLED_IRQ;
    NVIC_ISPR0 = 1u << UNHANDLED_IRQ;
    __asm volatile("dsb\n\tisb" ::: "memory");
}

static void do_stack_guard(void)
{
    CORTEX_M_STACK_GUARD_WORD = 0u;
    for (uint32_t k = 0; k < 100000000u; ++k) { /* the next clock tick sees it */
        __asm volatile("" ::: "memory");
    }
}

/* Each call takes 256 bytes of stack and keeps them live across the next call (no tail call,
 * no loop); 64 calls are four times the stack. */
__attribute__((noinline)) static uint32_t deep(uint32_t depth)
{
    volatile uint32_t pad[64];
    pad[0] = depth;
    uint32_t sum = depth == 0u ? 0u : deep(depth - 1u);
    __asm volatile("" ::"r"(pad) : "memory");
    return sum + pad[0];
}

static void do_stack_overflow(void)
{
    (void)deep(64u);
}

static void do_assert(void)
{
    volatile int one = 1;
    EXPLORE_ASSERT(one == 2);
}

static app_t notice_app; /* the application, only started by assert_notice */

static void do_assert_notice(void)
{
    app_def_t d = app_default_def();
    app_init(&notice_app, &d); /* sends its HELLO */
    volatile int one = 1;
    EXPLORE_ASSERT(one == 3);
}

static const struct {
    const char *name;
    void (*run)(void);
} cases[] = {
    {"usage_udf", do_udf},     {"usage_div0", do_div0},       {"bus", do_bus},
    {"memmanage", do_memmanage}, {"hard", do_hard},           {"nmi", do_nmi},
    {"irq", do_irq},           {"stack_guard", do_stack_guard}, {"stack_overflow", do_stack_overflow},
    {"assert", do_assert},     {"assert_notice", do_assert_notice},
};

int main(void)
{
    if (port_init() != 0) {
        semihost_write("FAIL: port_init\n");
        return 1;
    }
    const int n = semihost_cmdline(cmdline, sizeof cmdline);
    const char *arg = NULL;
    for (int k = 0; k < n; ++k) { /* the word after the image's name */
        if (cmdline[k] == ' ') {
            arg = &cmdline[k + 1];
        }
    }
    if (arg == NULL) {
        semihost_write("FAIL: no case given (-append CASE)\n");
        return 1;
    }
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        if (strcmp(arg, cases[k].name) == 0) {
            semihost_write("case ");
            semihost_write(arg);
            semihost_write("\n");
            cases[k].run();
            semihost_write("FAIL: no fault\n");
            return 1;
        }
    }
    semihost_write("FAIL: unknown case ");
    semihost_write(arg);
    semihost_write("\n");
    return 1;
}
