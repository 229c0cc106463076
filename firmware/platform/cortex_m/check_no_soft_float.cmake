# Fail when any of FILES references a floating-point helper of the ARM run-time ABI (soft-float
# arithmetic, conversions, comparisons): the core must be integer-only (docs/DESIGN.md, Units and
# numbers).
#   cmake -DNM=arm-none-eabi-nm -DFILES="a;b" -P check_no_soft_float.cmake
set(pattern "__aeabi_[fd][a-z0-9]*|__aeabi_u?[il]2[fd]|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sdt]f[23]|__float(un)?[sdt]i[sdt]f|__fix(uns)?[sdt]f[sdt]i|__extend[sd]f[dt]f2|__trunc[dt]f[sd]f2")
foreach(f ${FILES})
  # An archive is checked for what it needs (undefined symbols), a linked image for what it holds.
  if(f MATCHES "\\.elf$")
    set(flags "")
  else()
    set(flags "-u")
  endif()
  execute_process(COMMAND ${NM} ${flags} ${f} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NM} failed on ${f}")
  endif()
  string(REGEX MATCHALL "${pattern}" hits "${out}")
  if(hits)
    list(REMOVE_DUPLICATES hits)
    message(FATAL_ERROR "${f} pulls in floating-point helpers: ${hits}")
  endif()
  string(REGEX MATCHALL "U [A-Za-z_0-9]+" undefined "${out}")
  if(undefined)
    list(REMOVE_DUPLICATES undefined)
  endif()
  message("${f}: no floating-point helpers; needs: ${undefined}")
endforeach()
