#!/usr/bin/env python3
"""vehicle_numpy.py: the numpy/scipy side of bench_frf.sh and bench_modal.sh.

  vehicle_numpy.py frf MATRICES MODEL.json F1 F2 NF RTQ_FRF.bin
      FRFs of every displacement output to level and align, solved with
      numpy.linalg.solve once per frequency (loop) and once for all
      frequencies (stacked), with the same wheelbase delays as rtq-frf;
      checks them against rtq-frf --reim --binary output and prints
      "loop_s stacked_s max_rel_diff loop_cpu_s": wall seconds of the loop
      and of the stacked solve, the largest difference, CPU seconds of the
      loop (each the best of REPS runs, env REPS, default 1).
  vehicle_numpy.py locus MATRICES_V1 MATRICES_V2 V1 V2 V0 DV NS RTQ_LOCUS.bin
      Root locus with scipy.linalg.eig (eigenvalues only) of the state
      matrix at NS speeds V0, V0+DV, ...; C(v) = C0 + C1/v is recovered from
      the matrices at two speeds (creep damping ~ 1/v). Prints
      "seconds max_rel_diff cpu_seconds" against the rtq-modal --speeds
      --binary output (wall and CPU seconds of the loop, best of REPS).
  vehicle_numpy.py run OUT CMD...
      Runs CMD with stdout to OUT REPS times and prints "wall_s cpu_s", each
      the best: CPU seconds (user + system) from the child's rusage, to the
      microsecond (GNU time prints only to 10 ms, a tenth of rtq's time here).
MATRICES come from `rtq-modal --matrices` (text table, 1-based indices).
"""
import json
import os
import resource
import subprocess
import sys
import time

import best_run   # tests/bench/best_run.py: the timing of `run`

import numpy as np
import scipy.linalg


REPS = int(os.environ.get('REPS', '1'))


def best_of(fn):
    """Run fn REPS times: (its result, best wall s, best CPU s)."""
    wall = cpu = float('inf')
    for _ in range(REPS):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        wall = min(wall, time.perf_counter() - w0)
        cpu = min(cpu, time.process_time() - c0)
    return out, wall, cpu


def read_matrices(path):
    n = nin = None
    entries = []
    for line in open(path):
        if line.startswith('#@matrices.n='):
            n = int(line.split('=')[1])
        elif line.startswith('#@matrices.nin='):
            nin = int(line.split('=')[1])
        elif not line.startswith('#'):
            m, r, c, v = line.split()[:4]
            entries.append((m, int(r) - 1, int(c) - 1, float(v)))
    out = {k: np.zeros((n, n)) for k in ('M', 'C', 'K')}
    out.update({k: np.zeros((n, nin)) for k in ('Bk', 'Bc')})
    for m, r, c, v in entries:
        out[m][r, c] = v
    return out


def read_binary(path):
    with open(path, 'rb') as f:
        cols = None
        while True:
            line = f.readline().decode()
            if line.startswith('#@columns='):
                cols = line.strip().split('=', 1)[1].split()
            if line.startswith('#@end'):
                break
        data = np.frombuffer(f.read(), dtype='<f8')
    return cols, data.reshape(-1, len(cols))


def dof_labels(path):
    labels = {}
    for line in open(path):
        if not line.startswith('#') and line.startswith('M '):
            p = line.split()
            labels[p[4]] = int(p[1]) - 1
    return labels


def frf(argv):
    mats, model = read_matrices(argv[0]), json.load(open(argv[1]))
    f = np.linspace(float(argv[2]), float(argv[3]), int(argv[4]))
    M, C, K, Bk, Bc = (mats[k] for k in ('M', 'C', 'K', 'Bk', 'Bc'))
    v = model['speed_m_s']
    x = np.array([w['x_m'] for w in model['wheelsets']])
    labels = dof_labels(argv[0])
    outs = [(o['name'], labels[o['body'] + '.' + o['direction']]) for o in model['outputs']
            if o['quantity'] == 'displacement']
    rows = [r for _, r in outs]
    chans = (0, 1)                                  # level, align
    w = 2 * np.pi * f
    # delayed unit inputs: W[f, (i, ch), ch'] = exp(i w x_i / v) if ch == ch'
    W = np.zeros((len(f), Bk.shape[1], len(chans)), complex)
    for k, ch in enumerate(chans):
        W[:, ch::4, k] = np.exp(1j * np.outer(w, x) / v)

    def loop():
        H = np.empty((len(f), len(rows), len(chans)), complex)
        for j in range(len(f)):
            D = K - w[j] ** 2 * M + 1j * w[j] * C
            X = np.linalg.solve(D, (Bk + 1j * w[j] * Bc) @ W[j])
            H[j] = X[rows]
        return H

    def stacked():
        D = K[None] - (w ** 2)[:, None, None] * M[None] + 1j * w[:, None, None] * C[None]
        R = (Bk[None] + 1j * w[:, None, None] * Bc[None]) @ W
        return np.linalg.solve(D, R)[:, rows, :]

    H1, loop_s, loop_cpu = best_of(loop)
    H2, stacked_s, _ = best_of(stacked)
    cols, data = read_binary(argv[5])
    worst = 0.0
    for i, (name, _) in enumerate(outs):
        for k, ch in enumerate(('level', 'align')):
            h = data[:, cols.index(f'{name}.{ch}.re')] + 1j * data[:, cols.index(f'{name}.{ch}.im')]
            scale = np.max(np.abs(H1[:, i, k])) + 1e-300
            worst = max(worst, np.max(np.abs(h - H1[:, i, k])) / scale,
                        np.max(np.abs(H2[:, i, k] - H1[:, i, k])) / scale)
    print(f'{loop_s:.4f} {stacked_s:.4f} {worst:.3g} {loop_cpu:.4f}')


def locus(argv):
    m1, m2 = read_matrices(argv[0]), read_matrices(argv[1])
    v1, v2, v0, dv, ns = float(argv[2]), float(argv[3]), float(argv[4]), float(argv[5]), int(argv[6])
    # C(v) = C0 + C1/v from two speeds
    C1 = (m1['C'] - m2['C']) / (1 / v1 - 1 / v2)
    C0 = m1['C'] - C1 / v1
    M, K = m1['M'], m1['K']
    n = M.shape[0]
    Minv = np.diag(1 / np.diag(M))
    speeds = v0 + dv * np.arange(ns)

    def loop():
        eigs = []
        for s in speeds:
            A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ (C0 + C1 / s)]])
            eigs.append(scipy.linalg.eig(A, right=False))
        return eigs

    eigs, secs, cpu = best_of(loop)
    cols, data = read_binary(argv[7])
    worst = 0.0
    for k, s in enumerate(speeds):
        lam = eigs[k]
        lam = lam[lam.imag >= 0]
        rows = data[np.abs(data[:, 0] - s) < 1e-9 * s]
        mine = rows[:, cols.index('real')] + 1j * rows[:, cols.index('imag')]
        a, b = np.sort_complex(lam), np.sort_complex(mine)
        if len(a) != len(b):
            worst = np.inf
            break
        worst = max(worst, np.max(np.abs(a - b)) / np.max(np.abs(a)))
    print(f'{secs:.4f} {worst:.3g} {cpu:.4f}')


def run(argv):
    wall, cpu = best_run.best(argv, REPS)
    print(f'{wall:.4f} {cpu:.4f}')


if __name__ == '__main__':
    {'frf': frf, 'locus': locus, 'run': run}[sys.argv[1]](sys.argv[2:])
