# The rounding budget of simd_log (core/simd_log.hpp), the bound tests/unit/simd_log_test.cpp
# asserts: each rounding to nearest errs by at most half an ulp of the value it rounds, carried to
# the result with its weight (first order: products of two errors are ~2^-100 relative), plus the
# series' truncation and ln 2's split; summed, in ulps of the exact result, over m in
# [sqrt(1/2), sqrt(2)) (20,000 points) for k = -4..4 and a few large |k|. Run: python3 <this file>.
# Prints, per k, the largest budget, where, and its terms above 0.005 ulp.
import math

u = 2.0**-53


def h(v):  # half an ulp of v
    return 0.0 if v == 0 else 2.0**(math.floor(math.log2(abs(v))) - 53)


c = [2.0 / (2 * j + 1) for j in range(1, 11)]  # R(z) = sum_{j=1}^{10} c_j z^j


def budget(m, k):
    f = m - 1.0  # exact
    hf = 0.5 * f * f
    s = f / (2.0 + f)
    z = s * s
    r = [0.0] * 11  # Horner: r_10 = c_10, r_j = r_{j+1} z + c_j, R = r_1 z
    r[10] = c[9]
    for j in range(9, 0, -1):
        r[j] = r[j + 1] * z + c[j - 1]
    R = r[1] * z
    dR = sum(j * c[j - 1] * z**(j - 1) for j in range(1, 11))  # R'(z)
    g = hf + R
    p = s * g
    q = k * 1.90821492927058770002e-10
    t = p + q
    v = hf - t
    w = v - f
    L = math.log(m) + k * math.log(2.0)
    if L == 0:
        return 0.0, {}
    parts = {
        'f*f': 0.5 * h(f * f) * abs(1 - s),  # hf enters as -(1 - s) hf
        'division': (h(2 + f) / abs(2 + f) + h(s) / abs(s)) * abs(s) * abs(hf + R + 2 * z * dR),
        'z': h(z) * abs(s * dR),
        'horner': abs(s) * (sum(h(r[j]) * z**j for j in range(1, 10)) + h(R)),
        'coefficients': u * abs(s) * abs(R),
        'truncation': 2 * abs(s)**23 / (23 * (1 - z)),
        'hf+R, s*(hf+R)': abs(s) * h(g) + h(p),
        'k*ln2_lo, t': h(q) + h(t),
        'hf-t': h(v),
        'w': h(w),
        'ln2 split': abs(k) * 2.0**-86,
    }
    eL = math.floor(math.log2(abs(L)))
    # k ln2_hi is a multiple of 2^-32: k ln2_hi - w is exact when w is in the result's binade or above
    exact_last = k == 0 or (w != 0 and eL <= math.floor(math.log2(abs(w))))
    parts['last'] = 0.0 if exact_last else h(L)
    ulp = 2.0**(eL - 52)
    return sum(parts.values()) / ulp, {a: b / ulp for a, b in parts.items()}


N = 20000
lo, hi = math.sqrt(0.5), math.sqrt(2.0)
ms = [lo + (hi - lo) * i / N for i in range(N)]
overall = (0.0, None, None)
for k in list(range(-4, 5)) + [-1022, -100, -20, 20, 100, 1023]:
    worst, m = max((budget(m, float(k))[0], m) for m in ms if m != 1.0)
    terms = {a: round(b, 3) for a, b in budget(m, float(k))[1].items() if b > 0.005}
    print(f"k = {k}: {worst:.4f} ulp at m = {m:.6f}", terms)
    overall = max(overall, (worst, k, m))
print(f"largest: {overall[0]:.4f} ulp (k = {overall[1]}, m = {overall[2]:.6f})")
