# One case of the fault test image under QEMU (bounded by a timeout): the exit status must be the
# fault's port.h code, the report must match PATTERN, carry the CFSR and HFSR bits given, and the
# values the image announced ("expect pc=0x...", "expect bfar=0x...").
#   cmake -DQEMU=... -DMACHINE=... -DCPU=... -DIMAGE=... -DCASE=... -DCODE=... -DPATTERN=...
#         -DCFSR=... -DHFSR=... -P run_fault_test.cmake
execute_process(
  COMMAND timeout 60 ${QEMU} -M ${MACHINE} -cpu ${CPU} -display none -monitor none -nodefaults
          -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost
          -kernel ${IMAGE} -append ${CASE}
  INPUT_FILE /dev/null RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL CODE)
  message(FATAL_ERROR "${CASE}: exit status ${rc}, not ${CODE}")
endif()
string(REGEX MATCH "FAULT [^\n]*" report "${out}")
if(NOT report MATCHES "${PATTERN}")
  message(FATAL_ERROR "${CASE}: the report '${report}' does not match '${PATTERN}'")
endif()
foreach(reg cfsr hfsr)
  string(TOUPPER ${reg} want_var)
  set(want ${${want_var}})
  if(NOT want STREQUAL "0")
    if(NOT report MATCHES " ${reg}=(0x[0-9a-f]+)")
      message(FATAL_ERROR "${CASE}: no ${reg} in the report")
    endif()
    math(EXPR got "${CMAKE_MATCH_1} & ${want}" OUTPUT_FORMAT HEXADECIMAL)
    math(EXPR want_hex "${want}" OUTPUT_FORMAT HEXADECIMAL)
    if(NOT got STREQUAL want_hex)
      message(FATAL_ERROR "${CASE}: ${reg} ${CMAKE_MATCH_1} lacks the bits ${want_hex}")
    endif()
  endif()
endforeach()
string(REGEX MATCHALL "expect [a-z]+=0x[0-9a-f]+" expectations "${out}")
foreach(e IN LISTS expectations)
  string(REGEX MATCH "expect ([a-z]+)=(0x[0-9a-f]+)" _ "${e}")
  if(NOT report MATCHES " ${CMAKE_MATCH_1}=${CMAKE_MATCH_2}( |$)")
    message(FATAL_ERROR "${CASE}: the report does not give ${CMAKE_MATCH_1}=${CMAKE_MATCH_2}")
  endif()
endforeach()
message("${CASE}: exit status ${rc}, report as expected")
