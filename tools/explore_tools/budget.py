"""Memory budgets of a controller image: RAM, flash, worst-case stack, no heap.

    python3 budget.py --elf IMAGE.elf --ci-dir BUILD_DIR [--size arm-none-eabi-size]
                      [--nm arm-none-eabi-nm] [--ram-max-kib 160] [--flash-max-kib 256]
                      [--stack-max-bytes 4096] [--fpu] [--json OUT] [--no-fail]

Standard library only: the cross build runs it with the system's python3, before any venv.

RAM is .data + .bss + the reserved stack (every NOLOAD section in RAM), flash is .text + .rodata
+ .data's load image (arm-none-eabi-size -A, by section address). The worst-case stack comes
from GCC's call graph (-fcallgraph-info=su: one .ci file per object, each function with its
frame size): the deepest path from Reset_Handler, plus the deepest path of any exception
handler (every other *_Handler) with the hardware's exception frame on top (32 bytes; 104 with
the FPU's lazy stacking), for each of the exception levels that can nest (SysTick and a fault:
two). A function that runs on a stack of its own (the fault report, which the fault handlers
start on a reserved stack: --own-stack NAME=BYTES) is checked against that stack instead. The
graph must be acyclic (no recursion) and every call direct: an indirect call, a
function whose frame is dynamic (a VLA, alloca) or a function with no frame size that is not in
LIBRARY_FRAMES makes the check fail, naming it. No heap: the image may not contain malloc,
free, _sbrk or their reentrant forms.

Prints one table and ends with "budget: ok" or "budget: OVER: ..."; exit status 0 or 1, 2 on
bad usage or unreadable input.
"""
from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Dict, List, Optional, Set, Tuple

#: Frame sizes of the library functions the firmware may call, in bytes: newlib's string
#: functions and libgcc's helpers for the ARM EABI, measured from their disassembly (the
#: largest push + sub of each, rounded up to 8) with a margin. They call nothing that calls back.
LIBRARY_FRAMES: Dict[str, int] = {
    "memcpy": 32, "memset": 32, "memmove": 32, "memcmp": 32, "strlen": 16,
    "__aeabi_memcpy": 32, "__aeabi_memcpy4": 32, "__aeabi_memcpy8": 32,
    "__aeabi_memset": 32, "__aeabi_memset4": 32, "__aeabi_memclr": 32, "__aeabi_memclr4": 32,
    "__aeabi_uldivmod": 48, "__aeabi_ldivmod": 48, "__udivmoddi4": 48, "__aeabi_llsl": 8,
    "__aeabi_llsr": 8, "__aeabi_lasr": 8, "__aeabi_lmul": 16, "__aeabi_idiv": 16,
    "__aeabi_uidiv": 16, "__aeabi_idivmod": 16, "__aeabi_uidivmod": 16,
    "__builtin_memset": 32, "__builtin_memcpy": 32, "__builtin_memmove": 32,
}

#: Symbols that mean a heap is linked.
HEAP_SYMBOLS = ("malloc", "free", "calloc", "realloc", "_sbrk", "_sbrk_r", "_malloc_r", "_free_r",
                "_calloc_r", "_realloc_r")

EXCEPTION_FRAME = 32          #: bytes the core pushes on exception entry (R0-R3, R12, LR, PC, xPSR)
EXCEPTION_FRAME_FPU = 104     #: ... with the FPU context (S0-S15, FPSCR, and alignment)
NESTED_EXCEPTION_LEVELS = 2   #: SysTick, and a fault on top of it

_NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
_EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
_FRAME = re.compile(r"\\n(\d+) bytes \(([a-z,]+)\)")


class BudgetError(Exception):
    """Input that cannot be judged: exit 2."""


def read_call_graph(ci_files: List[Path]) -> Tuple[Dict[str, Tuple[int, str]], Dict[str, Set[str]]]:
    """(frames: title → (bytes, qualifier), calls: title → callee titles) over every .ci file."""
    frames: Dict[str, Tuple[int, str]] = {}
    calls: Dict[str, Set[str]] = {}
    for path in ci_files:
        for line in path.read_text(errors="replace").splitlines():
            m = _NODE.match(line)
            if m:
                title, label = m.group(1), m.group(2)
                f = _FRAME.search(label)
                if f:
                    frames[title] = (int(f.group(1)), f.group(2))
                continue
            m = _EDGE.match(line)
            if m:
                calls.setdefault(m.group(1), set()).add(m.group(2))
    return frames, calls


def deepest(root: str, frames: Dict[str, Tuple[int, str]], calls: Dict[str, Set[str]],
            problems: List[str]) -> Tuple[int, List[str]]:
    """(bytes, path) of the deepest call chain from ``root``; problems found are appended."""
    memo: Dict[str, Tuple[int, List[str]]] = {}
    on_path: List[str] = []

    def frame_of(fn: str) -> int:
        if fn in frames:
            size, kind = frames[fn]
            if kind != "static":
                problems.append(f"{fn}: its frame is {kind} (a VLA or alloca)")
            return size
        base = fn.split(":")[-1]
        if base in LIBRARY_FRAMES:
            return LIBRARY_FRAMES[base]
        if base == "__indirect_call":
            problems.append(f"an indirect call in {on_path[-1] if on_path else root}")
            return 0
        problems.append(f"{fn}: no frame size (not compiled with -fcallgraph-info, nor a known library function)")
        return 0

    def walk(fn: str) -> Tuple[int, List[str]]:
        if fn in memo:
            return memo[fn]
        if fn in on_path:
            cycle = on_path[on_path.index(fn):] + [fn]
            problems.append("recursion: " + " -> ".join(c.split(":")[-1] for c in cycle))
            return 0, [fn]
        on_path.append(fn)
        best = (0, [])
        for callee in sorted(calls.get(fn, ())):
            sub = walk(callee)
            if sub[0] > best[0]:
                best = sub
        on_path.pop()
        result = (frame_of(fn) + best[0], [fn] + best[1])
        memo[fn] = result
        return result

    return walk(root)


def section_sizes(size_tool: str, elf: Path) -> List[Tuple[str, int, int]]:
    """(name, size, address) of every allocated section (arm-none-eabi-size -A)."""
    out = subprocess.run([size_tool, "-A", str(elf)], check=True, capture_output=True, text=True).stdout
    rows = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1].isdigit() and parts[2].isdigit():
            rows.append((parts[0], int(parts[1]), int(parts[2])))
    return rows


def memory_use(sections: List[Tuple[str, int, int]]) -> Tuple[int, int, int]:
    """(flash bytes, RAM bytes, stack bytes): flash = sections below 0x20000000 plus .data's
    load image; RAM = sections at or above it; stack = the section named .stack. The .snapshot
    region (controller.ld's SNAPSHOT: flash kept for the explorer's snapshot, no code) is not the
    image's."""
    flash = ram = stack = 0
    for name, size, addr in sections:
        if size == 0 or name.startswith((".debug", ".comment", ".ARM.attributes")) or name == ".snapshot":
            continue
        if addr >= 0x20000000:
            ram += size
            if name == ".data":
                flash += size
            if name == ".stack":
                stack = size
        else:
            flash += size
    return flash, ram, stack


def heap_symbols(nm_tool: str, elf: Path) -> List[str]:
    out = subprocess.run([nm_tool, str(elf)], check=True, capture_output=True, text=True).stdout
    names = {ln.split()[-1] for ln in out.splitlines() if ln.strip()}
    return sorted(n for n in HEAP_SYMBOLS if n in names)


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description="Check a controller image's RAM, flash, stack and heap budgets.")
    ap.add_argument("--elf", type=Path, required=True, help="the linked image")
    ap.add_argument("--ci-dir", type=Path, action="append", required=True,
                    help="directory searched (recursively) for the .ci call-graph files; repeatable")
    ap.add_argument("--size", default="arm-none-eabi-size", help="the size tool")
    ap.add_argument("--nm", default="arm-none-eabi-nm", help="the nm tool")
    ap.add_argument("--ram-max-kib", type=float, default=160.0)
    ap.add_argument("--flash-max-kib", type=float, default=256.0)
    ap.add_argument("--stack-max-bytes", type=int, default=4096)
    ap.add_argument("--fpu", action="store_true", help="exception frames carry the FPU context (M4F)")
    ap.add_argument("--own-stack", action="append", default=[], metavar="NAME=BYTES",
                    help="NAME runs on a stack of its own of BYTES; its deepest path is checked against it")
    ap.add_argument("--json", type=Path, help="also write the figures here")
    ap.add_argument("--no-fail", action="store_true",
                    help="report only: exit 0 even when a budget is over (the build's print)")
    args = ap.parse_args(argv)
    try:
        if not args.elf.is_file():
            raise BudgetError(f"no image at {args.elf}")
        ci_files = sorted({p for d in args.ci_dir for p in d.rglob("*.ci")})
        if not ci_files:
            raise BudgetError(f"no .ci files under {', '.join(map(str, args.ci_dir))} "
                              "(compile with -fcallgraph-info=su)")
        frames, calls = read_call_graph(ci_files)
        flash, ram, reserved_stack = memory_use(section_sizes(args.size, args.elf))
        heap = heap_symbols(args.nm, args.elf)
    except (OSError, subprocess.CalledProcessError, BudgetError) as e:
        print(f"budget: {e}", file=sys.stderr)
        return 2

    problems: List[str] = []
    if "Reset_Handler" not in frames:
        print("budget: no Reset_Handler in the call graph", file=sys.stderr)
        return 2
    main_bytes, main_path = deepest("Reset_Handler", frames, calls, problems)
    handlers = sorted(t for t in frames if t.split(":")[-1].endswith("_Handler")
                      and t.split(":")[-1] != "Reset_Handler")
    isr_bytes, isr_path = 0, []
    for h in handlers:
        b, p = deepest(h, frames, calls, problems)
        if b > isr_bytes:
            isr_bytes, isr_path = b, p
    own: List[Tuple[str, int, int, List[str]]] = []
    for spec in args.own_stack:
        name, _, size = spec.partition("=")
        if name not in frames or not size.isdigit():
            print(f"budget: --own-stack {spec}: no such function in the call graph, or no size", file=sys.stderr)
            return 2
        b, p = deepest(name, frames, calls, problems)
        own.append((name, int(size), b, p))
    frame = EXCEPTION_FRAME_FPU if args.fpu else EXCEPTION_FRAME
    stack = main_bytes + NESTED_EXCEPTION_LEVELS * frame + isr_bytes

    over: List[str] = []
    if ram > args.ram_max_kib * 1024:
        over.append(f"RAM {ram} B > {args.ram_max_kib:g} KiB")
    if flash > args.flash_max_kib * 1024:
        over.append(f"flash {flash} B > {args.flash_max_kib:g} KiB")
    if stack > args.stack_max_bytes:
        over.append(f"worst-case stack {stack} B > {args.stack_max_bytes} B")
    if reserved_stack and stack > reserved_stack:
        over.append(f"worst-case stack {stack} B > the {reserved_stack} B the linker script reserves")
    for name, size, b, _ in own:
        if b > size:
            over.append(f"{name} needs {b} B of its own {size} B stack")
    if heap:
        over.append("heap linked: " + ", ".join(heap))
    over += sorted(set(problems))

    def short(path: List[str]) -> str:
        return " > ".join(p.split(":")[-1] for p in path)

    print(f"budget: {args.elf.name}")
    print(f"  flash   {flash:7d} B  {flash / 1024:6.1f} KiB of {args.flash_max_kib:g} KiB")
    print(f"  RAM     {ram:7d} B  {ram / 1024:6.1f} KiB of {args.ram_max_kib:g} KiB "
          f"(the stack reserved: {reserved_stack} B)")
    print(f"  stack   {stack:7d} B  of {args.stack_max_bytes} B: main {main_bytes} B + "
          f"{NESTED_EXCEPTION_LEVELS} x {frame} B exception frames + handler {isr_bytes} B")
    print(f"          deepest main path: {short(main_path)}")
    if isr_path:
        print(f"          deepest handler path: {short(isr_path)}")
    for name, size, b, p in own:
        print(f"  {name}: {b} B of its own {size} B stack ({short(p)})")
    print(f"  heap    {'none linked' if not heap else ', '.join(heap)}")
    print(f"  call graph: {len(frames)} functions from {len(ci_files)} objects, no recursion"
          if not any(p.startswith("recursion") for p in problems) else "  call graph: RECURSION")
    if args.json:
        args.json.write_text(json.dumps({
            "image": str(args.elf), "flash_bytes": flash, "ram_bytes": ram, "stack_bytes": stack,
            "stack_main_bytes": main_bytes, "stack_handler_bytes": isr_bytes,
            "stack_reserved_bytes": reserved_stack, "main_path": [p.split(":")[-1] for p in main_path],
            "heap_symbols": heap, "problems": sorted(set(problems)),
            "limits": {"ram_kib": args.ram_max_kib, "flash_kib": args.flash_max_kib,
                       "stack_bytes": args.stack_max_bytes}}, indent=2) + "\n")
    if over:
        print("budget: OVER: " + "; ".join(over))
        return 0 if args.no_fail else 1
    print("budget: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
