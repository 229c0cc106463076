# Cortex-M4F: hard-float ABI. The core uses no floating point; the FPU is for platform code.
# QEMU: -M mps2-an386 -cpu cortex-m4
set(EXPLORE_CPU cortex-m4f)
set(EXPLORE_QEMU_MACHINE mps2-an386)
set(EXPLORE_QEMU_CPU cortex-m4)
set(EXPLORE_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
