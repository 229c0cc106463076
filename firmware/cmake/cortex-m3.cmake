# Cortex-M3: no FPU, soft-float ABI. The core must not pull in any soft-float helper.
# QEMU: -M mps2-an385 -cpu cortex-m3
set(EXPLORE_CPU cortex-m3)
set(EXPLORE_QEMU_MACHINE mps2-an385)
set(EXPLORE_QEMU_CPU cortex-m3)
set(EXPLORE_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
