"""One process's wall time and peak memory, measured from a small launcher.

    python -S child_usage.py RECORD -- ARGV...

runs ``ARGV`` (its standard output to /dev/null, its standard error passed on), waits for
it with ``os.wait4`` and writes one line to the file ``RECORD``::

    wall_s=1.234567 maxrss_kb=456789 status=0

``wall_s`` is from just before the start to the end of the wait, ``maxrss_kb`` the child's
peak resident set (``ru_maxrss``), ``status`` its exit status (negative: the signal that
ended it).

**Why a launcher.** Linux carries a process's peak RSS across ``exec``: a child forked (or
vforked, as :mod:`subprocess` does) from a big parent reports at least the parent's peak,
however little it uses itself. The benchmark's own process holds numpy, a GL context and
the models, so its children's ``ru_maxrss`` would be the benchmark's. This launcher is a
bare interpreter (``-S``, standard library only, about 10 MB), and the process it starts
inherits only that. The file imports nothing from bumpkit for the same reason.
"""

import os
import subprocess
import sys
import time


def format_record(wall_s: float, maxrss_kb: int, status: int) -> str:
    return f"wall_s={wall_s:.6f} maxrss_kb={maxrss_kb} status={status}\n"


def main(argv: list[str]) -> int:
    if len(argv) < 3 or argv[1] != "--":
        sys.stderr.write("usage: python -S child_usage.py RECORD -- ARGV...\n")
        return 2
    record, command = argv[0], argv[2:]
    start = time.perf_counter()
    child = subprocess.Popen(command, stdout=subprocess.DEVNULL)
    _pid, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    code = os.waitstatus_to_exitcode(status)
    with open(record, "w") as out:
        out.write(format_record(wall, usage.ru_maxrss, code))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
