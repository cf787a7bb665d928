"""Phase-current asymmetry of a shorted winding (docs/diagnosis.md §11, third round).

Usage: python3 examples/diagnosis/phase-asymmetry.py RUN.csv [RUN.csv ...]  (emaphm simulate -o RUN.csv;
the fault from 1 s, the statistic over t > 1.5 s)
"""
# per sample |i|^2 = ia^2 + ib^2 + ic^2, phase share w_p = i_p^2 / |i|^2; q = |i| / (its centred
# 11-sample moving mean) - 1 (the modulation within a 10 ms bin); least squares of q on
# (w_p - 1/3), p = a, b, c (two independent columns: the shares sum to 1, so the minimum-norm
# solution is used via the a-b and a-c differences).
import sys, math
def load(p):
    rows = [l for l in open(p) if not l.startswith('#')]
    hdr = [h.split(' [')[0] for h in rows[0].strip().split(',')]
    cols = {h: k for k, h in enumerate(hdr)}
    data = [list(map(float, r.split(','))) for r in rows[1:]]
    return cols, data
def solve3(A, b):
    # Gaussian elimination of a 3x3 system
    M = [A[i][:] + [b[i]] for i in range(3)]
    for c in range(3):
        piv = max(range(c, 3), key=lambda r: abs(M[r][c])); M[c], M[piv] = M[piv], M[c]
        for r in range(3):
            if r != c:
                f = M[r][c] / M[c][c]
                M[r] = [x - f * y for x, y in zip(M[r], M[c])]
    return [M[i][3] / M[i][i] for i in range(3)]
for p in sys.argv[1:]:
    cols, d = load(p)
    ia, ib, ic = (cols[f'test.sensor.phase_{x}_current'] for x in 'abc')
    rows = [r for r in d if r[0] > 1.5]
    mag = [math.sqrt(r[ia] ** 2 + r[ib] ** 2 + r[ic] ** 2) for r in rows]
    A = [[0.0] * 3 for _ in range(3)]; b = [0.0] * 3; n = 0
    ss = [0.0, 0.0, 0.0]
    for k in range(5, len(rows) - 5):
        mean = sum(mag[k - 5:k + 6]) / 11
        if mean < 1.0: continue
        q = mag[k] / mean - 1
        n2 = mag[k] ** 2
        w = [rows[k][ia] ** 2 / n2 - 1 / 3, rows[k][ib] ** 2 / n2 - 1 / 3, 1.0]  # a, b shares + intercept
        for i in range(3):
            b[i] += w[i] * q
            for j in range(3): A[i][j] += w[i] * w[j]
        for i, c in enumerate((ia, ib, ic)): ss[i] += rows[k][c] ** 2
        n += 1
    ca, cb, _ = solve3(A, b)
    coef = [ca, cb, 0.0]
    m = sum(coef) / 3; coef = [x - m for x in coef]  # shares sum to 1: only differences matter
    rms = [math.sqrt(s / n) for s in ss]
    print(f"{p}: n {n} coef a/b/c {[round(x, 4) for x in coef]} argmax {'abc'[coef.index(max(coef))]} rms a/b/c {[round(x, 3) for x in rms]}")
