"""The memory budget checker: the deepest stack path over GCC's call graph, recursion and
unknown frames refused, RAM and flash by section."""
from __future__ import annotations

from pathlib import Path

from explore_tools import budget


def _ci(path: Path, nodes, edges) -> Path:
    lines = ['graph: { title: "x.c"']
    for title, size in nodes:
        label = f"{title.split(':')[-1]}\\nx.c:1:1\\n{size} bytes (static)" if size is not None else title
        lines.append(f'node: {{ title: "{title}" label: "{label}" }}')
    for a, b in edges:
        lines.append(f'edge: {{ sourcename: "{a}" targetname: "{b}" label: "x.c:2:3" }}')
    path.write_text("\n".join(lines + ["}"]) + "\n")
    return path


def test_deepest_path_sums_frames_along_the_worst_chain(tmp_path):
    ci = _ci(tmp_path / "a.ci", [("Reset_Handler", 8), ("main", 16), ("x.c:small", 40), ("big", 200),
                                 ("leaf", 24)],
             [("Reset_Handler", "main"), ("main", "x.c:small"), ("main", "big"), ("big", "leaf"),
              ("x.c:small", "memset")])
    frames, calls = budget.read_call_graph([ci])
    problems = []
    size, path = budget.deepest("Reset_Handler", frames, calls, problems)
    assert problems == []
    assert size == 8 + 16 + 200 + 24
    assert path == ["Reset_Handler", "main", "big", "leaf"]


def test_recursion_and_unknown_functions_are_problems(tmp_path):
    ci = _ci(tmp_path / "b.ci", [("Reset_Handler", 8), ("a", 16), ("b", 16), ("ext", None)],
             [("Reset_Handler", "a"), ("a", "b"), ("b", "a"), ("Reset_Handler", "ext")])
    frames, calls = budget.read_call_graph([ci])
    problems = []
    budget.deepest("Reset_Handler", frames, calls, problems)
    assert any(p.startswith("recursion: a -> b -> a") for p in problems), problems
    assert any(p.startswith("ext: no frame size") for p in problems), problems


def test_dynamic_frames_are_problems(tmp_path):
    ci = tmp_path / "c.ci"
    ci.write_text('node: { title: "Reset_Handler" label: "Reset_Handler\\nx.c:1:1\\n64 bytes (dynamic,bounded)" }\n')
    frames, calls = budget.read_call_graph([ci])
    problems = []
    assert budget.deepest("Reset_Handler", frames, calls, problems)[0] == 64
    assert problems and "dynamic" in problems[0]


def test_memory_use_splits_flash_and_ram_by_address():
    flash, ram, stack = budget.memory_use([(".text", 1000, 0x0), (".ARM.exidx", 8, 0x3E8),
                                           (".data", 100, 0x20000000), (".bss", 5000, 0x20000064),
                                           (".stack", 4096, 0x200013EC), (".comment", 50, 0)])
    assert flash == 1000 + 8 + 100      # .data's load image is in flash too
    assert ram == 100 + 5000 + 4096
    assert stack == 4096
