#!/usr/bin/env python3
"""Reconstruct the smoke-trail wind profiles A-G of the seed paper, plus a 1-percent design profile.

The seed paper (NASA Langley, "A study of launch-vehicle responses to detailed
characteristics of the wind profile") plots smoke-trail profiles A-G measured at NASA Wallops
Station but does not publish the data. This script builds stand-ins that reproduce every
feature the text, the RMS table and Table I give numbers for. The method:

1. Mean speed: piecewise-linear control points (peaks, shear layers, plateaus, steps) sampled
   on a 50-ft grid and convolved with a triangular kernel, so each corner becomes a smooth
   bend with a half-width of 100-400 ft. Between corners the shear is what the control points say.
2. Small-scale disturbances: a sum of Gaussian-windowed sine wave packets ("gusts") with
   random centres, wavelengths of 500-3000 ft and amplitudes of 1-5 ft/s, added to the speed
   (and, smaller, to the direction). Each profile has its own fixed random.Random(seed).
3. Direction: a smooth drift through control points (from ~250-290 deg, i.e. westerly tailwinds
   for an easterly launch).
4. Trails A, B, C: one common "true" wind T (built as in 1-3 from C's description) plus an
   independent, smooth vector error e_X for each trail (red noise in u and v, correlation
   length ~250 ft). The per-band amplitudes of the errors come from the paper's pairwise RMS
   table: with independent errors, rms(X-Y)^2 = s_X^2 + s_Y^2, a 3x3 linear solve per band.
   A few fixed-point passes then rescale the amplitudes so the sampled values hit the table.
5. design-1pct: a smooth synthetic profile in the style of the AFCRL 1-percent profile (linear
   buildup from 0, 0.045 1/s over the 1-km layer below a 300 ft/s peak at 35,000 ft, decrease above).

The output is deterministic. `python3 reconstruct.py` writes the CSV files next to this script.
`python3 reconstruct.py --check` re-reads them and prints the format, shear and RMS checks.
"""
import bisect
import math
import os
import random
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
STEP = 50  # ft
SITE = "NASA Wallops Station, Virginia"
DATE = "1963 (reconstructed; the paper gives no date)"
PAPER = ('NASA Langley Research Center, "A study of launch-vehicle responses to detailed '
         'characteristics of the wind profile" (seed paper)')
METHOD = ("reconstructed from the features described in the seed paper's text, figure captions "
          "and table I; the measured data are not published with the paper. ")

# Each spec gives: altitude range, speed control points (ft, ft/s), smoothing half-width (ft),
# direction control points (ft, deg), gust regions (lo, hi, count, amplitude ft/s), seed,
# source figure and a sentence on the imposed features.
SPECS = {
    "trail-c": dict(
        lo=13000, hi=60000, smooth=400, seed=3, fig="figure 2 and table I",
        speed=[(13000, 70), (17000, 82), (22000, 98), (27000, 205), (30000, 226), (32000, 214),
               (35000, 162), (38000, 141), (42000, 128), (46000, 113), (47500, 128),
               (50000, 121), (52000, 99), (55000, 92), (56500, 104), (60000, 90)],
        dirs=[(13000, 262), (25000, 268), (30000, 272), (40000, 266), (50000, 259), (60000, 256)],
        gusts=[(13000, 35000, 4, 1.0), (35000, 60000, 7, 3.0)],
        features="Imposed: 225 ft/s jet peak near 30,000 ft, a 0.021 1/s shear layer over "
                 "22,000-27,000 ft, shear reversal above the peak, a few small disturbances above "
                 "35,000 ft and small shear layers between 40,000 and 60,000 ft."),
    "trail-d": dict(
        lo=10000, hi=60000, smooth=400, seed=4, fig="figure 3 and table I",
        speed=[(10000, 40), (20000, 70), (28000, 95), (34000, 112), (37000, 122), (40000, 161),
               (43000, 142), (48000, 113), (53000, 100), (56000, 108), (60000, 95)],
        dirs=[(10000, 252), (25000, 262), (40000, 275), (60000, 280)],
        gusts=[(10000, 60000, 14, 2.0)],
        features="Imposed: a large shear layer of 0.013 1/s over 37,000-40,000 ft ending in a "
                 "~160 ft/s peak at 40,000 ft, shear reversal above it."),
    "trail-e": dict(
        lo=13000, hi=54000, smooth=200, seed=5, fig="figure 3 and table I",
        speed=[(13000, 45), (19000, 65), (20000, 88), (26000, 100), (32000, 120), (37000, 135),
               (40000, 125), (45000, 108), (50000, 95), (54000, 88)],
        dirs=[(13000, 275), (30000, 268), (54000, 258)],
        gusts=[(13000, 54000, 26, 2.5), (38000, 42000, 4, 4.5)],
        features="Imposed: gradual buildup with gusts throughout, a thin 0.020 1/s shear layer at "
                 "19,000-20,000 ft, no large reversal, winds decreasing above ~37,000 ft and "
                 "stronger fluctuations near 40,000 ft."),
    "trail-f": dict(
        lo=10000, hi=60000, smooth=300, seed=6, fig="figure 4 and table I",
        speed=[(10000, 20), (20000, 45), (30000, 80), (35000, 95), (37000, 125), (39000, 72),
               (40000, 48), (44000, 40), (50000, 38), (60000, 35)],
        dirs=[(10000, 258), (35000, 270), (60000, 264)],
        gusts=[(10000, 60000, 12, 2.0)],
        features="Imposed: a double shear layer between 35,000 and 40,000 ft (a rise from ~95 to "
                 "~125 ft/s over 35,000-37,000 ft, a 0.027 1/s decrease over 37,000-39,000 ft and "
                 "a further fall to ~45 ft/s at 40,000 ft), light winds above; the text gives no "
                 "speeds for F, and a wind that ends the layer well below where it began is what "
                 "lets a vehicle swing through the +-2 deg, +-300,000 ft-lb the paper reports."),
    "trail-g": dict(
        lo=8000, hi=60000, smooth=150, seed=7, fig="figure 4 and table I",
        speed=[(8000, 50), (10600, 55), (11000, 85), (14400, 89), (14900, 119), (18300, 123),
               (18600, 148), (22200, 152), (22800, 184), (26300, 188), (26700, 218), (30000, 230),
               (32000, 249), (35000, 301), (38000, 255), (41000, 206), (45000, 150),
               (50000, 130), (60000, 120)],
        dirs=[(8000, 265), (30000, 275), (60000, 270)],
        gusts=[(8000, 60000, 12, 2.0)],
        features="Imposed: five near-step increases (25-32 ft/s over 300-600 ft) between 10,000 and "
                 "30,000 ft, 0.017 1/s over 32,000-35,000 ft to a 300 ft/s peak at 35,000 ft, and "
                 "a large shear reversal above it (about 0.015 1/s, half the AFCRL 0.045 1/s or "
                 "less as the text says, down to 150 ft/s at 45,000 ft)."),
}
TABLE1 = {"trail-c": (5000, 22000, 27000, 0.021), "trail-d": (3000, 37000, 40000, 0.013),
          "trail-e": (1000, 19000, 20000, 0.020), "trail-f": (2000, 37000, 39000, 0.027),
          "trail-g": (3000, 32000, 35000, 0.017)}
BANDS = [(13000, 23000), (23000, 31000), (31000, 37000), (37000, 50000)]
RMS_PAPER = {("A", "B"): [1.5, 2.7, 1.4, None], ("B", "C"): [1.6, 3.1, 1.1, None],
             ("A", "C"): [1.4, 2.0, 1.2, 1.9]}
TOPS = {"A": 52000, "B": 37000, "C": 60000}


def pwl(points, h):
    """Piecewise-linear interpolation through (x, y) points, linear extrapolation outside."""
    xs = [p[0] for p in points]
    i = min(max(bisect.bisect_right(xs, h) - 1, 0), len(points) - 2)
    (x0, y0), (x1, y1) = points[i], points[i + 1]
    return y0 + (y1 - y0) * (h - x0) / (x1 - x0)


def smooth_pwl(points, hs, half_width):
    """Control-point polyline convolved with a triangular kernel of the given half-width (ft)."""
    m = max(1, half_width // STEP)
    ext = [hs[0] + k * STEP for k in range(-m, len(hs) + m)]
    raw = [pwl(points, h) for h in ext]
    w = [m + 1 - abs(k) for k in range(-m, m + 1)]
    tot = sum(w)
    return [sum(w[k] * raw[i + k] for k in range(2 * m + 1)) / tot for i in range(len(hs))]


def packets(rng, hs, regions):
    """Sum of Gaussian-windowed sine packets: centre uniform in [lo, hi], wavelength 500-3000 ft."""
    out = [0.0] * len(hs)
    for lo, hi, count, amp in regions:
        for _ in range(count):
            hc = rng.uniform(lo, hi)
            lam = math.exp(rng.uniform(math.log(500), math.log(3000)))
            a = amp * rng.uniform(0.5, 1.0) * rng.choice((-1, 1))
            phi = rng.uniform(0, 2 * math.pi)
            for i, h in enumerate(hs):
                x = (h - hc) / lam
                if abs(x) < 3:
                    out[i] += a * math.sin(2 * math.pi * x + phi) * math.exp(-x * x)
    return out


def red_noise(rng, n, m=5):
    """Gaussian white noise smoothed by a triangular kernel (m points), scaled to unit RMS."""
    white = [rng.gauss(0, 1) for _ in range(n + 2 * m)]
    w = [m + 1 - abs(k) for k in range(-m, m + 1)]
    out = [sum(w[k] * white[i + k] for k in range(2 * m + 1)) for i in range(n)]
    rms = math.sqrt(sum(x * x for x in out) / n)
    return [x / rms for x in out]


def to_uv(speed, dirn):
    r = math.radians(dirn)
    return -speed * math.sin(r), -speed * math.cos(r)


def from_uv(u, v):
    return math.hypot(u, v), math.degrees(math.atan2(-u, -v)) % 360.0


def base_profile(spec):
    hs = list(range(spec["lo"], spec["hi"] + STEP, STEP))
    rng = random.Random(spec["seed"])
    sp = smooth_pwl(spec["speed"], hs, spec["smooth"])
    gust = packets(rng, hs, spec["gusts"])
    dgust = packets(rng, hs, [(spec["lo"], spec["hi"], 6, 2.0)])  # degrees
    dirs = smooth_pwl(spec["dirs"], hs, 1000)
    return hs, [max(0.0, s + g) for s, g in zip(sp, gust)], [d + g for d, g in zip(dirs, dgust)]


def solve_sigma2(ab, bc, ac):
    """Independent errors: ab = sA2 + sB2, bc = sB2 + sC2, ac = sA2 + sC2 (squared RMS)."""
    half = (ab + bc + ac) / 2
    return {"A": half - bc, "B": half - ac, "C": half - ab}


def band_rms(hs, wx, wy, band, top):
    lo, hi = band
    d = [(x[0] - y[0]) ** 2 + (x[1] - y[1]) ** 2
         for h, x, y in zip(hs, wx, wy) if lo <= h < hi and h <= top]
    return math.sqrt(sum(d) / len(d))


def abc_profiles():
    """True wind T from trail C's description plus independent vector errors eA, eB, eC."""
    hs, sp, dr = base_profile(SPECS["trail-c"])
    truth = [to_uv(s, d) for s, d in zip(sp, dr)]
    rng = random.Random(1963)
    noise = {x: (red_noise(rng, len(hs)), red_noise(rng, len(hs))) for x in "ABC"}
    # target error std per trail and band (the 4th band has only A-C: split it evenly)
    sig = {x: [] for x in "ABC"}
    for b in range(3):
        s2 = solve_sigma2(*(RMS_PAPER[p][b] ** 2 for p in (("A", "B"), ("B", "C"), ("A", "C"))))
        for x in "ABC":
            sig[x].append(math.sqrt(s2[x]))
    for x in "AC":
        sig[x].append(RMS_PAPER[("A", "C")][3] / math.sqrt(2))
    sig["B"].append(sig["B"][2])
    target = {x: list(v) for x, v in sig.items()}

    def build():
        out = {}
        for x in "ABC":
            pts = []
            for (lo, hi), s in zip(BANDS, sig[x]):
                pts += [(lo + 500, s), (hi - 500, s)]
            env = [pwl(pts, h) / math.sqrt(2) for h in hs]  # per component
            nu, nv = noise[x]
            out[x] = [(t[0] + e * a, t[1] + e * b) for t, e, a, b in zip(truth, env, nu, nv)]
        return out

    for _ in range(8):  # rescale band amplitudes so the sampled pairwise RMS hit the table
        w = build()
        for b, band in enumerate(BANDS):
            got = {p: band_rms(hs, w[p[0]], w[p[1]], band, min(TOPS[p[0]], TOPS[p[1]]))
                   for p in RMS_PAPER}
            if b < 3:
                s2 = solve_sigma2(*(got[p] ** 2 for p in (("A", "B"), ("B", "C"), ("A", "C"))))
                for x in "ABC":
                    sig[x][b] *= math.sqrt(target[x][b] ** 2 / max(s2[x], 0.05))
            else:
                f = RMS_PAPER[("A", "C")][3] / got[("A", "C")]
                sig["A"][b] *= f
                sig["C"][b] *= f
    w = build()
    result = {}
    for x in "ABC":
        rows = [(h,) + from_uv(*uv) for h, uv in zip(hs, w[x]) if h <= TOPS[x]]
        result["trail-" + x.lower()] = rows
    return result


def write_csv(name, rows, source, method, extra=(), site=SITE, date=DATE):
    lines = [f"# name: {name}", f"# site: {site}", f"# date: {date}", f"# source: {source}",
             f"# method: {method}"] + [f"# {e}" for e in extra]
    lines.append("altitude_ft,speed_ft_s,direction_deg")
    for h, s, d in rows:
        d = round(d, 1)
        lines.append(f"{h},{max(0.0, s):.2f},{0.0 if d >= 360.0 else d:.1f}")
    with open(os.path.join(HERE, name + ".csv"), "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def generate():
    abc = abc_profiles()
    ab_note = ("A, B and C share one underlying wind; each adds its own smooth vector error sized "
               "from the paper's RMS difference table (13-23, 23-31, 31-37, 37-50 kft).")
    for name in ["trail-a", "trail-b", "trail-c", "trail-d", "trail-e", "trail-f", "trail-g"]:
        spec = SPECS[name] if name in SPECS else SPECS["trail-c"]
        if name in abc:
            rows = abc[name]
            fig = "figure 2, RMS table" + (" and table I" if name == "trail-c" else "")
            feats = (spec["features"] if name == "trail-c" else
                     "Imposed: an almost exact image of trail C (same underlying wind plus small "
                     "vector errors)" + (", ending near 37,000 ft where the trail became invisible."
                                         if name == "trail-b" else ", ending near 52,000 ft."))
            extra = [ab_note]
        else:
            hs, sp, dr = base_profile(spec)
            rows = list(zip(hs, sp, dr))
            fig, feats, extra = spec["fig"], spec["features"], []
        extra = extra + ["speeds are magnitudes of the horizontal wind vector; direction is the "
                         "meteorological 'from' direction (westerly = tailwind, easterly launch)"]
        write_csv(name, rows, f"{PAPER}, {fig}", METHOD + feats, extra)
    # synthetic design profile, AFCRL 1-percent style (Sissenwine; ref. 4 of the seed paper)
    hs = list(range(0, 60000 + STEP, STEP))
    pts = [(0, 0), (31700, 151.0), (35000, 301.2), (45000, 150), (60000, 100)]
    sp = smooth_pwl(pts, hs, 100)
    write_csv("design-1pct", [(h, s, 270.0) for h, s in zip(hs, sp)],
              "seed paper's description of the AFCRL 1-percent synthetic profile (ref. 4, Sissenwine)",
              "synthetic: piecewise-linear speed (0 at the surface, linear buildup to ~151 ft/s at "
              "31,700 ft, 0.045 1/s over the 1-km (3,300 ft) layer to a 300 ft/s peak at 35,000 ft, "
              "decrease to 150 ft/s at 45,000 ft and 100 ft/s at 60,000 ft) with corners rounded by "
              "a 100-ft triangular kernel; no turbulence; constant direction 270 deg.",
              ["not a measurement; a smooth envelope-style design wind for comparison runs"],
              site="none (synthetic design profile)", date="not applicable (synthetic)")


# ---------------------------------------------------------------- checks
NUM = {"alt": re.compile(r"^\d+$"), "spd": re.compile(r"^\d+\.\d{2}$"),
       "dir": re.compile(r"^\d+\.\d$")}


def parse(path):
    """Strict parser for the CSV shape described in the module docstring; returns (meta, rows, errors)."""
    meta, rows, errs, header = {}, [], [], None
    text = open(path, newline="").read()
    if not text.endswith("\n") or "\r" in text:
        errs.append("line endings")
    for n, ln in enumerate(text[:-1].split("\n"), 1):
        if ln == "" or ln != ln.rstrip():
            errs.append(f"line {n}: blank or trailing space")
        elif ln.startswith("#"):
            if header is not None:
                errs.append(f"line {n}: comment after header")
            m = re.match(r"^# (\w+): (.+)$", ln)
            if m and m.group(1) in ("name", "site", "date", "source", "method"):
                meta[m.group(1)] = m.group(2)
        elif header is None:
            header = ln
            if ln != "altitude_ft,speed_ft_s,direction_deg":
                errs.append("bad header")
        else:
            f = ln.split(",")
            if len(f) != 3 or not all(NUM[k].match(x) for k, x in zip(("alt", "spd", "dir"), f)):
                errs.append(f"line {n}: bad row {ln!r}")
                continue
            h, s, d = int(f[0]), float(f[1]), float(f[2])
            if rows and h <= rows[-1][0]:
                errs.append(f"line {n}: altitude not increasing")
            if not (math.isfinite(s) and s >= 0 and 0 <= d < 360):
                errs.append(f"line {n}: value out of range")
            rows.append((h, s, d))
    for k in ("name", "site", "date", "source", "method"):
        if k not in meta:
            errs.append(f"missing metadata {k}")
    if meta.get("name") != os.path.basename(path)[:-4]:
        errs.append("name mismatch")
    return meta, rows, errs


def max_shear(hs, vs, dh, lo=None, hi=None):
    """max |V(h+dh)-V(h)|/dh over windows inside [lo, hi]; returns (shear, h, dV)."""
    best = (0.0, None, 0.0)
    for i, h in enumerate(hs):
        if h + dh > hs[-1] or (hi is not None and h + dh > hi):
            break
        if lo is not None and h < lo:
            continue
        j = bisect.bisect_left(hs, h + dh)
        v2 = vs[j] if hs[j] == h + dh else pwl([(hs[j - 1], vs[j - 1]), (hs[j], vs[j])], h + dh)
        if abs(v2 - vs[i]) / dh > best[0]:
            best = (abs(v2 - vs[i]) / dh, h, v2 - vs[i])
    return best


def check():
    names = ["trail-a", "trail-b", "trail-c", "trail-d", "trail-e", "trail-f", "trail-g",
             "design-1pct"]
    data, ok_all = {}, True
    print("== format and summary ==")
    for name in names:
        meta, rows, errs = parse(os.path.join(HERE, name + ".csv"))
        data[name] = rows
        hs, vs, ds = zip(*rows)
        steps = {b - a for a, b in zip(hs, hs[1:])}
        ipk = max(range(len(vs)), key=vs.__getitem__)
        ok_all &= not errs
        print(f"{name:12s} format {'OK' if not errs else 'FAIL ' + '; '.join(errs[:3])}: "
              f"{hs[0]}-{hs[-1]} ft, {len(rows)} rows, step {sorted(steps)} ft, "
              f"peak {vs[ipk]:.1f} ft/s at {hs[ipk]} ft, dir {min(ds):.1f}-{max(ds):.1f} deg")
    print("\n== max shear |dV|/dh (1/s) [window bottom-top ft, dV ft/s] ==")
    for name in names:
        hs, vs, _ = zip(*data[name])
        cols = []
        for dh in (1000, 3000, 5000):
            s, h, dv = max_shear(hs, vs, dh)
            cols.append(f"{dh}: {s:.4f} [{h}-{h + dh}, {dv:+.1f}]")
        print(f"{name:12s} " + "  ".join(cols))
    print("\n== Table I comparison (max over the whole profile at the Table I thickness) ==")
    for name, (dh, lo, hi, ref) in TABLE1.items():
        hs, vs, _ = zip(*data[name])
        s, h, dv = max_shear(hs, vs, dh)
        err = 100 * (s - ref) / ref
        where = abs(h - lo) <= 1500 and abs(h + dh - hi) <= 1500
        good = abs(err) <= 10 and where
        ok_all &= good
        print(f"{name}: dh={dh} ft  max {s:.4f} at {h}-{h + dh} ft (dV {dv:+.1f} ft/s, "
              f"{'increase' if dv > 0 else 'decrease'})  Table I {ref:.3f} at {lo}-{hi} ft  "
              f"error {err:+.1f} %  layer {'matches' if where else 'WRONG'}  "
              f"{'PASS' if good else 'FAIL'}")
    hs, vs, _ = zip(*data["trail-g"])
    s, h, dv = max_shear(hs, vs, 3000, hi=30000)
    print(f"trail-g steps: max 3000-ft shear below 30,000 ft {s:.4f} at {h}-{h + 3000} ft; "
          f"max 500-ft shear there {max_shear(hs, vs, 500, hi=30000)[0]:.4f}")
    hs, vs, _ = zip(*data["design-1pct"])
    s, h, dv = max_shear(hs, vs, 3300)
    print(f"design-1pct: max shear over 3300 ft (1 km) {s:.4f} at {h}-{h + 3300} ft "
          f"(target 0.045, error {100 * (s - 0.045) / 0.045:+.1f} %)")
    print("\n== RMS vector wind difference (ft/s), reconstructed vs paper ==")
    uv = {x: {h: to_uv(s, d) for h, s, d in data["trail-" + x.lower()]} for x in "ABC"}
    print("pair   " + "".join(f"{lo // 1000}-{hi // 1000} kft".rjust(20) for lo, hi in BANDS))
    for (x, y), ref in RMS_PAPER.items():
        cells = []
        for (lo, hi), r in zip(BANDS, ref):
            common = [h for h in uv[x] if h in uv[y] and lo <= h < hi]
            if r is None or not common:
                cells.append("--  (paper --)".rjust(20))
                continue
            val = math.sqrt(sum((uv[x][h][0] - uv[y][h][0]) ** 2 + (uv[x][h][1] - uv[y][h][1]) ** 2
                                for h in common) / len(common))
            ok_all &= 1 / 1.3 <= val / r <= 1.3
            cells.append(f"{val:.2f} (paper {r:.1f})".rjust(20))
        print(f"{x}-{y}    " + "".join(cells))
    print("\nALL CHECKS PASS" if ok_all else "\nSOME CHECKS FAILED")
    return ok_all


if __name__ == "__main__":
    if "--check" in sys.argv[1:]:
        sys.exit(0 if check() else 1)
    generate()
    print("wrote", ", ".join(sorted(f for f in os.listdir(HERE) if f.endswith(".csv"))))
