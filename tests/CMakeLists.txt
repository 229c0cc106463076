# Tests, each labelled for CTest's -L/-LE (the unit test preset leaves out integration, scenario
# and install):
#   core/, host/, hostsim/  unit         cmocka tests of the core, the host bridge, the simulator,
#   link/                                and the serial link library
#   bench/                  bench        the core benchmark driver runs every operation
#   integration/            integration  real processes over real LCM
#   scenario/               scenario     whole explorations, the golden command stream
#   install/                install      the installed package used by another project
set(CMAKE_DIRECTORY_LABELS unit)
add_subdirectory(core)
add_subdirectory(host)
add_subdirectory(hostsim)
add_subdirectory(link)
unset(CMAKE_DIRECTORY_LABELS)
add_subdirectory(bench)
add_subdirectory(integration)
add_subdirectory(scenario)
add_subdirectory(install)
