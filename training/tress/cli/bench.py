"""Measurement commands on one hairstyle file: bench guides (paper Table 1) and bench spectrum
(paper Fig. 6), with their plots."""
from __future__ import annotations

from pathlib import Path

from tqdm import tqdm

from tress import formats
from tress.cli.command import command
from tress.cli.inputs import decomposed, guides_row, on_canonical_scalp, resampled

SPECTRUM_CUTS = (4, 6, 8, 10, 12, 16, 20, 32)  # Fig. 6 / Table 6 cut-offs


def add_commands(sub) -> None:
    from tress.core.guides import METHODS

    bench = command(sub, "bench", None, "measurements on a hairstyle", json_flag=False)
    bench_sub = bench.add_subparsers(dest="bench")
    p = command(bench_sub, "guides", _bench_guides, "chamfer and time of every guide method (paper Table 1)")
    p.add_argument("input", type=Path)
    p.add_argument("-k", type=int, default=512)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--methods", nargs="+", choices=METHODS, default=list(METHODS))
    p.add_argument("--plot", type=Path, help="draw each method's guides over the dense set (PNG)")
    p = command(bench_sub, "spectrum", _bench_spectrum, "low-pass error per cut-off, DCT/DFT x "
                "position/derivative (paper Fig. 6)")
    p.add_argument("input", type=Path)
    p.add_argument("--plot", type=Path, help="write the curves as a PNG")
    p.add_argument("--cuts", type=int, nargs="+", default=list(SPECTRUM_CUTS))


def _bench_guides(args):
    from tress.core.guides import select_guides

    spectrum = decomposed(formats.read(args.input))
    features = spectrum.world_low()
    chosen = [select_guides(features, args.k, method, seed=args.seed, root_uv=spectrum.root_uv)
              for method in tqdm(args.methods, desc="guide methods", unit="method", disable=None)]
    rows = [guides_row(g) for g in chosen]
    if args.plot:
        _plot_guides(args.plot, features, chosen)
    lines = [f"guides k={args.k} from {len(features)} strands "
             "(chamfer between guides and dense set, world-space low-pass curves, m^2)",
             f"{'method':<10} {'chamfer x1e-4':>14} {'seconds':>9}"]
    lines += [f"{r['method']:<10} {r['chamfer'] * 1e4:>14.4f} {r['seconds']:>9.2f}" for r in rows]
    return {"input": str(args.input), "k": args.k, "strands": len(features), "methods": rows}, "\n".join(lines)


def _bench_spectrum(args):
    from tress.core.spectral import DEFAULT, lowpass_error

    hair = formats.read(args.input)
    unit = "m" if on_canonical_scalp(hair) else "file units"
    strands = resampled(hair, DEFAULT.n_points).dense()
    filters = [(t, d) for t in ("dct", "dft") for d in ("derivative", "position")]
    errors = {f"{t}-{d}": [lowpass_error(strands, cut, t, d) for cut in args.cuts] for t, d in filters}
    if args.plot:
        _plot_spectrum(args.plot, args.cuts, errors, unit)
    lines = [f"mean point error of the low-pass strands ({unit}), {len(strands)} strands",
             f"{'cut-off':<18}" + "".join(f"{c:>10}" for c in args.cuts)]
    lines += [f"{name:<18}" + "".join(f"{e:>10.4g}" for e in errs) for name, errs in errors.items()]
    data = {"input": str(args.input), "strands": len(strands), "cuts": list(args.cuts),
            "unit": unit, "mean_point_error": errors}
    return data, "\n".join(lines)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path) -> None:
    """Save a figure atomically: a temp file beside the target, then rename."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp)
    _pyplot().close(fig)
    tmp.replace(path)


def _plot_guides(path, features, chosen) -> None:
    """One side view per method: the dense low-pass strands in grey, the guides in colour."""
    from matplotlib.collections import LineCollection

    plt = _pyplot()
    fig, axes = plt.subplots(1, len(chosen), figsize=(3.2 * len(chosen), 4.0), dpi=120, squeeze=False)
    side = features[:, :, [2, 1]]  # (N, P, 2): z to the right (face), y up
    for ax, guides in zip(axes[0], chosen):
        ax.add_collection(LineCollection(side, colors="0.75", linewidths=0.3))
        ax.add_collection(LineCollection(side[guides.index], colors="C3", linewidths=0.8))
        ax.set_title(f"{guides.method}\nchamfer {guides.loss * 1e4:.3f}e-4", fontsize=9)
        ax.set_aspect("equal")
        ax.autoscale()
        ax.axis("off")
    fig.tight_layout()
    _save(fig, path)


def _plot_spectrum(path, cuts, errors, unit: str) -> None:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 3.6), dpi=120)
    for name, errs in errors.items():
        transform, domain = name.split("-")
        ax.plot(cuts, errs, marker="o", label=f"{transform.upper()} on {domain}s")
    ax.set(xlabel="low-pass cut-off (coefficients)", ylabel=f"mean point error ({unit})", yscale="log",
           title="Low-pass reconstruction error (paper Fig. 6)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    _save(fig, path)
