# Run the self-test image under QEMU (bounded by a timeout) and compare its interval digest
# with the host build's, bit for bit.
#   cmake -DQEMU=... -DMACHINE=... -DCPU=... -DIMAGE=... -DHOST_DIGEST=... -P run_qemu_selftest.cmake
execute_process(
  COMMAND timeout 120 ${QEMU} -M ${MACHINE} -cpu ${CPU} -display none -monitor none -serial none
          -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost
          -kernel ${IMAGE}
  INPUT_FILE /dev/null RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the self-test image exited with status ${rc} under QEMU (${MACHINE}, ${CPU})")
endif()
execute_process(COMMAND ${HOST_DIGEST} RESULT_VARIABLE hrc OUTPUT_VARIABLE host_out)
if(NOT hrc EQUAL 0)
  message(FATAL_ERROR "the host digest program failed with status ${hrc}")
endif()
foreach(what interval_digest scene_digest)
  string(REGEX MATCH "${what} [^\n]*" target_line "${out}")
  string(REGEX MATCH "${what} [^\n]*" host_line "${host_out}")
  message("target: ${target_line}\nhost:   ${host_line}")
  if(target_line STREQUAL "" OR NOT target_line STREQUAL host_line)
    message(FATAL_ERROR "host and target ${what} differ")
  endif()
endforeach()
