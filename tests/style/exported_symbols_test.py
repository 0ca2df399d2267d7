#!/usr/bin/env python3
"""The project's shared libraries export C++ symbols only (every defined dynamic symbol is
mangled, _Z...), besides the linker's own (_init, _fini, _edata, _end, __bss_start). A break-it
review: libl2d_common exported the C symbol `on_interrupt` (an extern "C" handler inside an
anonymous namespace keeps external linkage), and a consumer that defined a function of that name
took over the library's signal handler: l2d::interrupt_signal() stayed 0 after SIGINT.

usage: exported_symbols_test.py LIBRARY.so...   (exit 1 naming each unmangled symbol)"""
import subprocess
import sys

LINKER = {"_init", "_fini", "_edata", "_end", "__bss_start"}


def unmangled(library):
    out = subprocess.run(["nm", "-D", "--defined-only", library], check=True, capture_output=True, text=True).stdout
    names = [line.split()[-1] for line in out.splitlines() if len(line.split()) >= 3]
    if not names:
        raise SystemExit(f"{library}: nm listed no defined symbols (not a shared library?)")
    return [n for n in names if not n.startswith("_Z") and n not in LINKER]


def main(libraries):
    if not libraries:
        raise SystemExit(__doc__)
    bad = {lib: unmangled(lib) for lib in libraries}
    for lib, names in bad.items():
        for name in names:
            print(f"{lib}: exports the unmangled symbol {name} (give it internal linkage: static, or an anonymous namespace without extern \"C\")")
    return 1 if any(bad.values()) else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
