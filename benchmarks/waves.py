"""Wave speed: moorfsi against raschii (where raschii has the feature), in one run.

    python benchmarks/waves.py [--points 1000000] [--repeats 3] [--json PATH]

Cases:
- irregular sea, 100 JONSWAP components at ``--points`` points: elevation, velocity
  (plain and Wheeler-stretched) and material acceleration (moorfsi's numba kernel; raschii
  has no irregular waves, so the peer is a plain numpy evaluation of the same sum, in
  chunks, which also checks the numbers);
- Airy velocity at ``--points`` points: moorfsi vs raschii ``AiryWave.velocity``;
- Fenton (N = 20) velocity at ``--points / 10`` points: moorfsi vs raschii
  ``FentonWave.velocity(all_points_wet=True)``;
- Fenton solve, N = 20 and 30, H = 0.7 H_break, T = 8 s, d = 30 m: moorfsi from the
  period; raschii from the wavelength (one Newton solve, like ours) and from the period
  (raschii's secant search over solves).

Prints median wall times and the ratio raschii (or numpy) / moorfsi; ``--json`` writes
them.  The numba kernels are compiled (and cached) before timing.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys

from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import time_it  # noqa: E402


def numpy_velocity(wave, x, z, t, chunk=20_000):
    """The same linear sum (no stretching, heading 0) in plain numpy."""
    out = np.empty((x.size, 3))
    k = wave.wavenumbers
    omega = wave.omegas
    a = wave.amplitudes
    d = wave.depth
    for start in range(0, x.size, chunk):
        part = slice(start, start + chunk)
        phase = np.outer(x[part], k) - np.outer(t[part], omega) + wave.phases
        zz = z[part][:, None]
        ch = np.cosh(k * (zz + d)) / np.sinh(k * d)
        sh = np.sinh(k * (zz + d)) / np.sinh(k * d)
        out[part, 0] = (a * omega * ch * np.cos(phase)).sum(axis=1)
        out[part, 1] = 0.0
        out[part, 2] = (a * omega * sh * np.sin(phase)).sum(axis=1)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", help="write the results to this JSON file")
    args = parser.parse_args()

    import raschii

    from moorfsi.waves import JONSWAP, Airy, Fenton, Irregular, fenton_breaking_height

    rng = np.random.default_rng(1)
    n = args.points
    depth = 50.0
    x = rng.uniform(0.0, 500.0, n)
    y = np.zeros(n)
    z = rng.uniform(-depth, -1.0, n)
    t = rng.uniform(0.0, 100.0, n)
    rows = []

    def add(case, ours, peer=None, peer_name="", note=""):
        rows.append({"case": case, "moorfsi_s": ours, "peer": peer_name, "peer_s": peer,
                     "ratio_peer_over_moorfsi": (peer / ours) if peer else None,
                     "note": note})

    spectrum = JONSWAP(4.0, 10.0)
    sea = Irregular(spectrum, depth, 100, 0.05, 0.4, seed=3, stretching="none")
    sea_wheeler = Irregular(spectrum, depth, 100, 0.05, 0.4, seed=3)
    sea.velocity(x[:10], y[:10], z[:10], t[:10])  # compile
    sea_wheeler.acceleration(x[:10], y[:10], z[:10], t[:10])
    ours = time_it(lambda: sea.elevation(x, y, t), args.repeats)
    add(f"irregular 100 comp: elevation, {n} pts", ours)
    ours = time_it(lambda: sea.velocity(x, y, z, t), args.repeats)
    peer = time_it(lambda: numpy_velocity(sea, x, z, t), max(1, args.repeats - 2))
    difference = np.max(np.abs(sea.velocity(x[:20000], y[:20000], z[:20000], t[:20000])
                               - numpy_velocity(sea, x[:20000], z[:20000], t[:20000])))
    add(f"irregular 100 comp: velocity, {n} pts", ours, peer, "numpy (same sum)",
        f"max |difference| {difference:.1e} m/s")
    ours = time_it(lambda: sea_wheeler.velocity(x, y, z, t), args.repeats)
    add(f"irregular 100 comp: velocity Wheeler, {n} pts", ours)
    ours = time_it(lambda: sea_wheeler.acceleration(x, y, z, t), args.repeats)
    add(f"irregular 100 comp: material accel. Wheeler, {n} pts", ours)

    airy = Airy(2.0, 8.0, depth)
    their_airy = raschii.get_wave_model("Airy")[0](height=2.0, depth=depth, period=8.0)
    zb = z + depth
    ours = time_it(lambda: airy.velocity(x, y, z, 1.0), args.repeats)
    peer = time_it(lambda: their_airy.velocity(x, zb, 1.0, all_points_wet=True), args.repeats)
    add(f"Airy velocity, {n} pts", ours, peer, "raschii AiryWave")

    height = 0.7 * fenton_breaking_height(8.0, 30.0)
    model = raschii.get_wave_model("Fenton")[0]
    fenton = Fenton(height, 8.0, 30.0, n_fourier=20)
    their_fenton = model(height=height, depth=30.0, length=fenton.wavelength, N=20)
    m = max(n // 10, 1)
    zf = rng.uniform(-30.0, -1.0, m)
    ours = time_it(lambda: fenton.velocity(x[:m], y[:m], zf, 1.0), args.repeats)
    peer = time_it(lambda: their_fenton.velocity(x[:m], zf + 30.0, 1.0, all_points_wet=True),
                   args.repeats)
    add(f"Fenton N=20 velocity, {m} pts", ours, peer, "raschii FentonWave")

    for order in (20, 30):
        ours = time_it(lambda: Fenton(height, 8.0, 30.0, n_fourier=order), args.repeats)
        wavelength = Fenton(height, 8.0, 30.0, n_fourier=order).wavelength
        peer = time_it(lambda: model(height=height, depth=30.0, length=wavelength, N=order),
                       max(1, args.repeats - 1))
        add(f"Fenton solve N={order} (raschii from length)", ours, peer, "raschii FentonWave")
        peer = time_it(lambda: model(height=height, depth=30.0, period=8.0, N=order), 1)
        add(f"Fenton solve N={order} (raschii from period)", ours, peer, "raschii FentonWave")

    width = max(len(r["case"]) for r in rows)
    print(f"{'case':<{width}}  {'moorfsi (s)':>12}  {'peer (s)':>10}  {'peer/moorfsi':>12}  peer")
    for r in rows:
        peer = f"{r['peer_s']:.4g}" if r["peer_s"] else "-"
        ratio = f"{r['ratio_peer_over_moorfsi']:.3g}" if r["ratio_peer_over_moorfsi"] else "-"
        print(f"{r['case']:<{width}}  {r['moorfsi_s']:>12.4g}  {peer:>10}  {ratio:>12}  "
              f"{r['peer']} {r['note']}")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"benchmark": "waves", "points": n, "repeats": args.repeats,
                       "python": platform.python_version(), "machine": platform.machine(),
                       "rows": rows}, handle, indent=2)
            handle.write("\n")


if __name__ == "__main__":
    main()
