# tests/integration — real processes over real LCM, in a private network namespace.
#
# integration_lockstep: explore-firmware and the Python frame source (explore_tools.framesource)
# as two processes over udpm://239.255.76.67:7667?ttl=0 inside `unshare -n`; 2000 frames and
# 6 malformed packets; every seq answered with a stop, every bad packet counted by reason.
# Needs root (or CAP_SYS_ADMIN) for the namespace: without it the test FAILS, it never falls
# back to the host network.

add_test(NAME integration_lockstep
  COMMAND ${EXPLORE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_test.py
          --firmware $<TARGET_FILE:explore-firmware>
          --types-python ${EXPLORE_LCMTYPES_PYTHON_DIR}
          --tools ${PROJECT_SOURCE_DIR}/tools
          --frames 2000 --bad-packets 6)
set_tests_properties(integration_lockstep PROPERTIES TIMEOUT 180 LABELS integration)

# The command line: --help works, a bad option is a usage error (exit 2).
add_test(NAME integration_firmware_help COMMAND explore-firmware --help)
set_tests_properties(integration_firmware_help PROPERTIES
  PASS_REGULAR_EXPRESSION "--exit-after-idle" LABELS integration)
# Every bad option (unknown, missing value, out of range, not a number, conflicting) must exit
# with status 2 and one message naming it; a failure of any other kind does not pass.
add_test(NAME integration_firmware_bad_option
  COMMAND ${EXPLORE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/firmware_options_test.py
          --firmware $<TARGET_FILE:explore-firmware>)
set_tests_properties(integration_firmware_bad_option PROPERTIES TIMEOUT 120 LABELS integration)

# hostsim and explore-firmware over real LCM in a private namespace (tools/netns-run): lockstep,
# determinism of the whole run's log, SIGINT, a missing firmware, a bad world; a firmware killed
# or stopped mid-run, a simulator killed mid-run (the firmware's watchdog), a second publisher's DONE, a run directory in use, a log that cannot be
# written.
foreach(case lockstep determinism sigint sigterm no_firmware bad_world
             firmware_killed firmware_stopped simulator_killed spoofed_done out_in_use full_disk)
  add_test(NAME integration_hostsim_${case}
    COMMAND ${PROJECT_SOURCE_DIR}/tools/netns-run -- ${EXPLORE_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/hostsim_test.py ${case}
            --hostsim $<TARGET_FILE:hostsim> --firmware $<TARGET_FILE:explore-firmware>
            --worlds ${PROJECT_SOURCE_DIR}/hostsim/worlds --types-python ${EXPLORE_LCMTYPES_PYTHON_DIR})
  set_tests_properties(integration_hostsim_${case} PROPERTIES TIMEOUT 180 LABELS integration)
endforeach()
# Hostile input (tests/integration/hostile_test.py): a world nested 200 000 deep, numbers out of
# range, 40 landmarks, a directory as the world (refused before the run by hostsim and the
# launcher), 20 000 obstacles, foreign seq numbers mid-run, a flood of 10 000 frames, time going
# backwards, trailing bytes, an id seen 16 times, frames dropped on the bus: each handled and
# counted as docs/DESIGN.md says.
foreach(case deep_nesting bad_numbers many_obstacles wedge_seq flood frame_rules dropped_frames)
  add_test(NAME integration_hostile_${case}
    COMMAND ${PROJECT_SOURCE_DIR}/tools/netns-run -- ${EXPLORE_PYTHON}
            ${CMAKE_CURRENT_SOURCE_DIR}/hostile_test.py ${case}
            --hostsim $<TARGET_FILE:hostsim> --firmware $<TARGET_FILE:explore-firmware>
            --worlds ${PROJECT_SOURCE_DIR}/hostsim/worlds --types-python ${EXPLORE_LCMTYPES_PYTHON_DIR}
            --tools ${PROJECT_SOURCE_DIR}/tools)
  set_tests_properties(integration_hostile_${case} PROPERTIES TIMEOUT 300 LABELS integration)
endforeach()
add_test(NAME integration_hostsim_help COMMAND hostsim --help)
set_tests_properties(integration_hostsim_help PROPERTIES PASS_REGULAR_EXPRESSION "--max-sim-time" LABELS integration)

# The serial link on the host (tests/integration/link_test.py): explore-controller (firmware/app
# on this host) ⇄ explore-link ⇄ LCM. options: explore-link takes explore-firmware's explorer
# options alike, and refuses its own bad ones; lockstep: a 30 s hostsim run gives explore-
# firmware's commands and statuses, byte for byte, and the replay of its log is identical; pty:
# the replay over a pty; faults: a scripted controller's foreign version, refusal, silence,
# closing and restart, each with its message and exit status.
foreach(case options lockstep pty faults)
  set(_link_cmd ${EXPLORE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/link_test.py ${case}
      --link $<TARGET_FILE:explore-link> --controller $<TARGET_FILE:explore-controller>
      --firmware $<TARGET_FILE:explore-firmware> --hostsim $<TARGET_FILE:hostsim>
      --worlds ${PROJECT_SOURCE_DIR}/hostsim/worlds --types-python ${EXPLORE_LCMTYPES_PYTHON_DIR}
      --tools ${PROJECT_SOURCE_DIR}/tools)
  if(NOT case STREQUAL "options")
    list(PREPEND _link_cmd ${PROJECT_SOURCE_DIR}/tools/netns-run --)
  endif()
  add_test(NAME integration_link_${case} COMMAND ${_link_cmd})
  set_tests_properties(integration_link_${case} PROPERTIES TIMEOUT 300 LABELS integration)
endforeach()
add_test(NAME integration_link_help COMMAND explore-link --help)
set_tests_properties(integration_link_help PROPERTIES
  PASS_REGULAR_EXPRESSION "--reply-timeout-ms" LABELS integration)
