#!/usr/bin/python3
"""best_run.py - best wall and CPU seconds of a command, by rusage.

Usage: best_run.py OUT CMD...
    Runs CMD REPS times (env REPS, default 1) with stdout to OUT and prints
    "wall_s cpu_s", each the best of the runs. CPU seconds are user + system
    from the child's rusage (wait4), to the microsecond: GNU time prints them
    to 10 ms only, 10-30 % of a 0.05-0.25 s process. Before every run the
    files matching the glob in env RM (if set) are removed, so that each run
    writes a new file (a rename over an old one costs the process the old
    file's page cache). Exits 1 when CMD fails.
"""
import glob
import os
import resource
import subprocess
import sys
import time


def best(argv, reps):
    wall = cpu = float('inf')
    rm = os.environ.get('RM')
    for _ in range(reps):
        for f in glob.glob(rm) if rm else []:
            os.unlink(f)
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        w0 = time.perf_counter()
        with open(argv[0], 'wb') as out:
            if subprocess.run(argv[1:], stdout=out).returncode != 0:
                sys.exit('best_run.py: error: %s failed' % argv[1])
        wall = min(wall, time.perf_counter() - w0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = min(cpu, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return wall, cpu


if __name__ == '__main__':
    w, c = best(sys.argv[1:], int(os.environ.get('REPS', '1')))
    print(f'{w:.4f} {c:.4f}')
