# Run a test image under QEMU (bounded by a timeout) with -append ARG and optional extra QEMU
# options (EXTRA, a list); it passes when the image exits 0.
#   cmake -DQEMU=... -DMACHINE=... -DCPU=... -DIMAGE=... -DARG=... [-DEXTRA=...] -P run_qemu_image.cmake
execute_process(
  COMMAND timeout 120 ${QEMU} -M ${MACHINE} -cpu ${CPU} -display none -monitor none -nodefaults
          -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost
          ${EXTRA} -kernel ${IMAGE} -append ${ARG}
  INPUT_FILE /dev/null RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${IMAGE} ${ARG}: exit status ${rc} under QEMU (${MACHINE}, ${CPU})")
endif()
