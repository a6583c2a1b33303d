"""How far the table's scaled Burckhardt curves put μmax on Magic Formula tyres.

A noise-free check of the method's own limit (docs/method.md, "The table's shapes"): for
Magic Formula tyres μ(s) = D·sin(C·atan(B·s)) (E = 0, B from the peak at s_op, as the
simulator's `magic_formula_shaped`) over a grid of shape factors C, peaks D and s_op,
the slip swept as an ABS sweeps it (from 0.3 s_op to `top` × s_op), the road the
recognition picks (the least unscaled squared error, Eq. 14), its least-squares scale k
and the μmax it then reports (k × the road's peak), where the sweep reaches half that
road's s_op (the excitation rule). Prints, per sweep, the share of tyres whose μmax is
within 0.1 of the truth and the relative error's quantiles. No noise, no RLS, no band.

Run: python3 scripts/analysis/shape_error.py
"""
import itertools
import math

# `roadid config default`'s table: c1, c2, c3.
ROADS = {
    "ice": (0.05, 306.39, 0.001),
    "snow": (0.195, 94.13, 0.0646),
    "wet cobblestone": (0.4, 33.71, 0.12),
    "wet asphalt": (0.857, 33.82, 0.35),
    "dry cement": (1.197, 25.17, 0.54),
    "dry asphalt": (1.28, 23.99, 0.52),
}
SHAPES = [1.4, 1.5, 1.65, 1.8, 1.9]  # Pacejka's longitudinal C is about 1.65
PEAKS = [0.3, 0.5, 0.8, 1.0, 1.2]
OPTIMAL_SLIPS = [0.06, 0.1, 0.15, 0.2]
SWEEPS = [1.0, 1.3, 2.0]


def burckhardt(road, s):
    c1, c2, c3 = road
    return c1 * (1 - math.exp(-c2 * s)) - c3 * s


def peak(road):
    c1, c2, c3 = road
    s = min(1.0, max(0.0, math.log(c1 * c2 / c3) / c2))
    return burckhardt(road, s), s


def magic_formula(mu_max, s_op, shape, s):
    b = math.tan(math.pi / (2 * shape)) / s_op
    return mu_max * math.sin(shape * math.atan(b * s))


def reported(mu_max, s_op, shape, top):
    """The μmax the recognition reports, or None where the excitation rule refuses."""
    slips = [s_op * (0.3 + (top - 0.3) * i / 99) for i in range(100)]
    mus = [magic_formula(mu_max, s_op, shape, s) for s in slips]
    fits = []
    for road in ROADS.values():
        curve = [burckhardt(road, s) for s in slips]
        fits.append((sum((m - c) ** 2 for m, c in zip(mus, curve)), road, curve))
    _, road, curve = min(fits, key=lambda f: f[0])
    road_peak, road_s_op = peak(road)
    if max(slips) < 0.5 * road_s_op:
        return None
    k = sum(m * c for m, c in zip(mus, curve)) / sum(c * c for c in curve)
    return k * road_peak


def main():
    print("sweep to | tyres | within 0.1 | |rel. error| median  p90  p95  max")
    for top in SWEEPS:
        errors, within = [], 0
        for shape, mu_max, s_op in itertools.product(SHAPES, PEAKS, OPTIMAL_SLIPS):
            got = reported(mu_max, s_op, shape, top)
            if got is None:
                continue
            errors.append(abs(got - mu_max) / mu_max)
            within += abs(got - mu_max) <= 0.1
        errors.sort()
        q = lambda p: errors[min(len(errors) - 1, int(p * len(errors)))]
        print(
            f"{top:>5.1f} s_op | {len(errors):5d} | {within / len(errors):9.0%} | "
            f"{q(0.5):.3f} {q(0.9):.3f} {q(0.95):.3f} {errors[-1]:.3f}"
        )


if __name__ == "__main__":
    main()
