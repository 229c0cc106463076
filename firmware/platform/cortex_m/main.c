/*
 * main.c — the controller firmware (explore-controller.elf): the application of firmware/app on
 * this platform, announcing the CPU it was built for (EXPLORE_CPU: cortex-m4f or cortex-m3).
 */
#include "explore/app.h"
#include "explore/link.h"

#if defined(EXPLORE_CPU_CORTEX_M4F)
#define CONTROLLER_CPU LINK_CPU_CORTEX_M4F
#elif defined(EXPLORE_CPU_CORTEX_M3)
#define CONTROLLER_CPU LINK_CPU_CORTEX_M3
#else
#error "build with EXPLORE_CPU_CORTEX_M4F or EXPLORE_CPU_CORTEX_M3 (firmware/cmake/<cpu>.cmake)"
#endif

int main(void)
{
    app_def_t d = app_default_def();
    d.cpu = (uint8_t)CONTROLLER_CPU;
    app_run(&d);
}
