"""tools/bench's reading of explore-firmware's own costs from its exit line."""
from explore_tools import bench


def test_firmware_costs_per_frame():
    line = ("explore-firmware: exit reason=signal packets=10 frames=8 commands=10 watchdog=0 "
            "rejected=2 obs_repeated=0 step_ns=160000 finish_ns=80000 handler_ns=400000")
    c = bench.firmware_costs({"firmware_last_line": line})
    assert c["core_us"] == 20.0      # 160 µs over the 8 frames the core stepped
    assert c["finish_us"] == 10.0
    assert c["handler_us"] == 50.0


def test_firmware_costs_of_a_whole_step_before_the_command():
    # an explore-firmware without finish_ns: the whole step before the command, nothing after
    line = "explore-firmware: exit reason=signal frames=8 step_ns=160000 handler_ns=400000"
    c = bench.firmware_costs({"firmware_last_line": line})
    assert c["core_us"] == 20.0 and c["finish_us"] == 0.0 and c["handler_us"] == 50.0


def test_firmware_costs_missing_are_nan():
    for line in ("", "explore-firmware: exit reason=signal frames=0 step_ns=1 finish_ns=1 handler_ns=2",
                 "explore-firmware: exit reason=signal frames=5 handler_ns=2",
                 "explore-firmware: exit reason=signal frames=5"):
        c = bench.firmware_costs({"firmware_last_line": line})
        assert all(v != v for v in c.values())  # NaN
