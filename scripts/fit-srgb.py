#!/usr/bin/env python3
"""The constants of apps/illum-view/shaders/present.frag's sRGB encoding.

sRGB's curve 1.055 c^(1/2.4) - 0.055 on [0.0031308, 1], fitted by least squares (on points
spaced both evenly and logarithmically) as a c + b c^(1/2) + d c^(1/4) + e c^(1/8) + f: square
roots are cheap on llvmpipe, pow is not. Prints the weights and the largest error in 8-bit
levels (0.019). Plain Python, no packages.
"""

LOW = 0.0031308
BASIS = (1.0, 0.5, 0.25, 0.125)  # exponents; the constant term is added


def curve(c):
    return 1.055 * c ** (1 / 2.4) - 0.055


def features(c):
    return [c ** e for e in BASIS] + [1.0]


def solve(a, b):
    """Gaussian elimination with partial pivoting."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for i in range(n):
        p = max(range(i, n), key=lambda r: abs(m[r][i]))
        m[i], m[p] = m[p], m[i]
        for r in range(n):
            if r != i:
                f = m[r][i] / m[i][i]
                for c in range(i, n + 1):
                    m[r][c] -= f * m[i][c]
    return [m[i][n] / m[i][i] for i in range(n)]


def main():
    steps = 4000
    xs = [LOW * (1 / LOW) ** (i / steps) for i in range(steps + 1)]
    xs += [LOW + (1 - LOW) * i / steps for i in range(steps + 1)]
    n = len(BASIS) + 1
    a = [[0.0] * n for _ in range(n)]
    b = [0.0] * n
    for x in xs:
        f = features(x)
        t = curve(x)
        for i in range(n):
            b[i] += f[i] * t
            for j in range(n):
                a[i][j] += f[i] * f[j]
    w = solve(a, b)
    check = [LOW * (1 / LOW) ** (i / 100000) for i in range(100001)]
    err = max(abs(sum(wi * fi for wi, fi in zip(w, features(x))) - curve(x)) for x in check)
    print("weights (c, c^1/2, c^1/4, c^1/8, 1):", ", ".join(f"{v:.9f}" for v in w))
    print(f"largest error: {err * 255:.4f} of an 8-bit level")


if __name__ == "__main__":
    main()
