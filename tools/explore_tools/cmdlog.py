"""The command stream of a run: the SHA-256 of every EXPLORE_CMD payload in a log, in log order.

The same world and seed give the same commands, bit for bit; this digest is how the scenario
golden test and the sweep's determinism check compare two runs.
"""
from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Optional, Tuple


def command_hash(log: Path, channel: Optional[str] = None) -> Tuple[str, int]:
    """(hex SHA-256 over the payloads of ``channel`` (default: the command channel,
    ``lcmtypes.channels.CMD``) in ``log``, number of those messages)."""
    import lcm
    if channel is None:
        from explore_tools import lcmtypes
        channel = lcmtypes.channels.CMD
    h = hashlib.sha256()
    n = 0
    for ev in lcm.EventLog(str(log), "r"):
        if ev.channel == channel:
            h.update(ev.data)
            n += 1
    return h.hexdigest(), n
