#!/usr/bin/env python3
"""Peer benchmark: pt against Mitsuba 3 on `cornell` at equal time (see bench/peer/README.md).

Run with any Python 3.9+ (`python3 bench/peer/peer_bench.py`, or `just peer-bench`). The
driver needs only the standard library: it creates target/peer-venv with the pinned Mitsuba
(requirements.txt), runs every Mitsuba render in a worker process inside that venv (this same
file, `_mitsuba-worker`), runs pt, and measures every image with `pt compare --json` against
one cached Mitsuba reference, so both renderers are measured by one code.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
if not TARGET.is_absolute():
    TARGET = ROOT / TARGET
VENV = TARGET / "peer-venv"
REQUIREMENTS = HERE / "requirements.txt"

WIDTH = HEIGHT = 256
# Mitsuba's max_depth counts path vertices (1 = only emitters seen directly); pt's --max-depth
# counts bounces: Mitsuba's 8 is pt's 7.
MITSUBA_MAX_DEPTH = 8
PT_MAX_DEPTH = MITSUBA_MAX_DEPTH - 1
PT_BASE = ["render", "--scene", "cornell", "--max-depth", str(PT_MAX_DEPTH)]
# pt's rows: a stage and its options each. The first is like-for-like with Mitsuba's default
# (stage 4 with independent samples, no roulette); the second is what pt renders by default
# for a plain path tracer (stage 5's throughput roulette, Owen-scrambled Sobol).
PT_VARIANTS = ["iterative-pt --sampler independent", "russian-roulette --sampler sobol"]

VARIANTS = ["llvm_ad_rgb", "scalar_rgb"]
SAMPLERS = ["independent", "multijitter"]
BASELINE = ("llvm_ad_rgb", "independent")

# Where Debian's libllvm19 puts the library Dr.Jit's LLVM backend loads. LLVM 15 (Debian 12's
# default libllvm15) crashes Dr.Jit 1.5, so an explicit LLVM 19 is required.
LLVM_CANDIDATES = [
    "/usr/lib/x86_64-linux-gnu/libLLVM-19.so",
    "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1",
    "/usr/lib/llvm-19/lib/libLLVM.so",
    "/usr/lib/aarch64-linux-gnu/libLLVM-19.so",
]
LLVM_INSTALL = "apt-get update && apt-get install -y libllvm19"



def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def run(cmd: list, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([str(c) for c in cmd], check=True, **kw)


# ---------------------------------------------------------------------------------------------
# Setup: the venv with Mitsuba, LLVM 19, pt.


def venv_python() -> Path:
    return VENV / "bin" / "python"


def pinned() -> dict:
    pins = {}
    for line in REQUIREMENTS.read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, version = line.split("==")
            pins[name.strip()] = version.strip()
    return pins


def ensure_venv() -> dict:
    """Creates target/peer-venv and installs the pinned Mitsuba into it; returns the versions."""
    pins = pinned()
    if not venv_python().exists():
        log(f"creating {VENV}")
        run([sys.executable, "-m", "venv", VENV])
    probe = "import json, importlib.metadata as m; print(json.dumps({p: m.version(p) for p in %r}))"
    try:
        out = subprocess.run(
            [venv_python(), "-c", probe % list(pins)], capture_output=True, text=True, check=True
        ).stdout
        have = json.loads(out)
    except (subprocess.CalledProcessError, json.JSONDecodeError):
        have = {}
    if have != pins:
        log(f"installing {', '.join(f'{k}=={v}' for k, v in pins.items())} into {VENV}")
        run([venv_python(), "-m", "pip", "install", "-q", "--disable-pip-version-check", "-r", REQUIREMENTS])
    return pins


def find_libllvm(install: bool) -> str:
    """The libLLVM-19 for Dr.Jit's LLVM backend: DRJIT_LIBLLVM_PATH if set, else Debian's."""
    env = os.environ.get("DRJIT_LIBLLVM_PATH")
    if env:
        if not Path(env).exists():
            sys.exit(f"DRJIT_LIBLLVM_PATH={env} does not exist")
        if "15" in Path(env).name:
            log(f"warning: DRJIT_LIBLLVM_PATH={env} looks like LLVM 15, which crashes Dr.Jit; use LLVM 19")
        return env
    for c in LLVM_CANDIDATES:
        if Path(c).exists():
            return c
    if install:
        log(f"libLLVM 19 not found; running: {LLVM_INSTALL}")
        run(["sh", "-c", LLVM_INSTALL])
        for c in LLVM_CANDIDATES:
            if Path(c).exists():
                return c
    sys.exit(
        "Mitsuba's llvm_ad_rgb variant needs LLVM 19 (LLVM 15 crashes). Run, as root:\n"
        f"    {LLVM_INSTALL}\n"
        "then run this again (or pass --install-llvm to let it do that), or point\n"
        "DRJIT_LIBLLVM_PATH at a libLLVM-19.so."
    )


def ensure_pt(pt: str | None) -> Path:
    if pt:
        return Path(pt).resolve()
    log("building pt (cargo build --release -p pt-cli)")
    run(["cargo", "build", "--release", "-q", "-p", "pt-cli"], cwd=ROOT)
    return TARGET / "release" / "pt"


# ---------------------------------------------------------------------------------------------
# Renders and metrics.


class Bench:
    def __init__(self, args, versions: dict, libllvm: str, pt: Path):
        self.args = args
        self.versions = versions
        self.libllvm = libllvm
        self.pt = pt
        self.out = Path(args.out_dir)
        self.out.mkdir(parents=True, exist_ok=True)

    def mitsuba(self, tag: str, variant: str, sampler: str, spp: int, repeat: int, seed: int,
                warmup_spp: int = 0, passes: int = 1, filt: str = "box", rr_depth: int | None = None) -> dict:
        """Runs the worker: `repeat` renders of `spp` spp (each the mean of `passes` passes)."""
        stats = self.out / f"{tag}.json"
        cmd = [venv_python(), __file__, "_mitsuba-worker", "--clock", self.args.clock, "--variant", variant, "--sampler", sampler,
               "--spp", spp, "--repeat", repeat, "--seed", seed, "--passes", passes, "--filter", filt,
               "--threads", self.args.threads, "--out-prefix", self.out / tag, "--stats", stats]
        if warmup_spp:
            cmd += ["--warmup-spp", warmup_spp]
        if rr_depth is not None:
            cmd += ["--rr-depth", rr_depth]
        env = dict(os.environ, DRJIT_LIBLLVM_PATH=self.libllvm)
        run(cmd, env=env)
        return json.loads(stats.read_text())

    def pt_render(self, out: Path, budget: list, seed: int, variant: str = PT_VARIANTS[0]) -> dict:
        stage, *options = variant.split()
        stats = out.with_suffix(".json")
        cmd = [self.pt, *PT_BASE, "--stage", stage, *options, "--threads", self.args.threads,
               "--clock", self.args.clock, *budget, "--seed", seed, "--out", out, "--stats", stats]
        run(cmd, stdout=subprocess.DEVNULL)
        return json.loads(stats.read_text())

    def compare(self, image: Path, reference: Path) -> dict:
        js = image.with_suffix(".cmp.json")
        run([self.pt, "compare", image, reference, "--json", js], stdout=subprocess.DEVNULL)
        return json.loads(js.read_text())

    def reference(self) -> Path:
        """Mitsuba llvm independent at --ref-spp, rendered once and cached under target/peer/."""
        a = self.args
        passes = max(1, -(-a.ref_spp // a.ref_pass_spp))
        spp = -(-a.ref_spp // passes)  # per pass
        key = {"mitsuba": self.versions, "variant": BASELINE[0], "sampler": BASELINE[1],
               "filter": "box", "max_depth": MITSUBA_MAX_DEPTH, "spp": spp * passes, "passes": passes,
               "seed": 100000, "size": [WIDTH, HEIGHT], "passes_kept": True}
        tag = f"reference-{spp * passes}spp"
        image, meta = self.out / f"{tag}-r0.exr", self.out / f"{tag}.key.json"
        if image.exists() and meta.exists() and json.loads(meta.read_text()) == key:
            log(f"reference: cached {image}")
            return image
        log(f"reference: Mitsuba {BASELINE[0]} {BASELINE[1]}, {spp * passes} spp in {passes} passes (once)")
        self.mitsuba(tag, BASELINE[0], BASELINE[1], spp, 1, key["seed"], passes=passes)
        meta.write_text(json.dumps(key, indent=1))
        return image

    def row(self, name: str, sampler: str, runs: list) -> dict:
        """`runs`: dicts with seconds, spp, mse, relmse. Medians over the repeats."""
        med = lambda k: statistics.median(r[k] for r in runs)  # noqa: E731
        return {
            "renderer": name, "sampler": sampler, "repeats": len(runs),
            "spp": med("spp"), "seconds": med("seconds"),
            "paths_per_second": med("paths_per_second"),
            "mse": med("mse"), "relmse": med("relmse"),
            "efficiency": med("efficiency"), "mean": med("mean"), "runs": runs,
        }


def measured(bench: Bench, image: Path, ref: Path, seconds: float, spp: int) -> dict:
    m = bench.compare(image, ref)
    return {"image": str(image), "spp": spp, "seconds": seconds,
            "paths_per_second": WIDTH * HEIGHT * spp / seconds,
            "mse": m["mse"], "relmse": m["relmse"], "efficiency": 1.0 / (m["mse"] * seconds),
            "mean": m["mean_a"], "reference_mean": m["mean_b"]}


def run_bench(bench: Bench) -> dict:
    """`--repeat` rounds, each rendering every configuration once (Mitsuba llvm independent
    first, pt last), so that load from elsewhere on the machine hits all of them alike."""
    a = bench.args
    ref = bench.reference()
    configs = [(v, s) for v in a.variants for s in a.samplers]
    if BASELINE not in configs:
        sys.exit("the benchmark needs Mitsuba llvm_ad_rgb independent: it sets the time and the ratios")
    configs.sort(key=lambda c: c != BASELINE)
    runs = {c: [] for c in configs + a.pt_variants}
    for r in range(a.repeat):
        for variant, sampler in configs:
            tag = f"mitsuba-{variant}-{sampler}-{a.spp}spp-round{r}"
            log(f"round {r + 1}/{a.repeat}: Mitsuba {variant} {sampler}, {a.spp} spp")
            st = bench.mitsuba(tag, variant, sampler, a.spp, 1, seed=1 + r, rr_depth=a.rr_depth,
                               warmup_spp=a.spp if variant.startswith("llvm") else 1)
            run0 = st["runs"][0]
            m = measured(bench, Path(run0["image"]), ref, run0["seconds"], st["sampler_sample_count"])
            m.update({k: run0[k] for k in ("jit_compile_ms", "kernel_ms", "kernels_compiled") if k in run0})
            m["warmup_seconds"] = st["warmup"]["seconds"]
            runs[(variant, sampler)].append(m)
        # Equal time: the median of Mitsuba llvm independent's seconds so far.
        target = statistics.median(x["seconds"] for x in runs[BASELINE])
        for v, variant in enumerate(a.pt_variants):
            log(f"round {r + 1}/{a.repeat}: pt {variant} --time {target:.3f}")
            image = bench.out / f"pt-{v}-equal-time-round{r}.exr"
            st = bench.pt_render(image, ["--time", f"{target:.3f}"], seed=1 + r, variant=variant)
            runs[variant].append(measured(bench, image, ref, st["seconds"], st["spp"]))
    rows = [bench.row(f"Mitsuba {v}", s, runs[(v, s)]) for v, s in configs]
    for variant in a.pt_variants:
        stage, *options = variant.split()
        rows.append(bench.row(f"pt {stage}", " ".join(options) or "default", runs[variant]))
    base = rows[0]["efficiency"]
    for row in rows:
        row["efficiency_ratio"] = row["efficiency"] / base
    return {"reference": str(ref), "rows": rows}


def fmt(x: float) -> str:
    return f"{x:.4g}" if abs(x) < 1e5 else f"{x:.3e}"


def table(result: dict, a) -> str:
    lines = [
        "| renderer | sampler | spp | seconds | paths/s | MSE | relMSE | efficiency 1/(MSE s) | eff / Mitsuba llvm independent |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in result["rows"]:
        spp = r["spp"]
        lines.append(
            f"| {r['renderer']} | {r['sampler']} | {spp:g} | {r['seconds']:.3f} | {r['paths_per_second'] / 1e6:.3f} M "
            f"| {r['mse']:.4e} | {r['relmse']:.4e} | {fmt(r['efficiency'])} | {r['efficiency_ratio']:.3f} |"
        )
    lines.append("")
    lines.append(
        f"cornell {WIDTH}x{HEIGHT}, box filter, Mitsuba max_depth {MITSUBA_MAX_DEPTH} = pt --max-depth {PT_MAX_DEPTH}, "
        f"{a.threads} threads; medians of {a.repeat} runs; reference: {Path(result['reference']).name} "
        f"(Mitsuba llvm_ad_rgb independent); pt at equal time to Mitsuba llvm independent "
        f"(`--time`); times on the {a.clock} clock."
    )
    jit = [r.get("jit_compile_ms", 0) for row in result["rows"] for r in row["runs"]]
    lines.append(
        f"JIT compilation inside the timed Mitsuba runs: at most {max(jit):.1f} ms; "
        f"load average before / after: {result['load_average_before'][0]:.2f} / {result['load_average'][0]:.2f} "
        f"({os.cpu_count()} cores)."
    )
    return "\n".join(lines)


def run_check(bench: Bench) -> dict:
    """Does pt's cornell match Mitsuba's cornell_box()? pt at --check-pt-spp (in 8 independent
    passes) against the reference (whose passes are kept): the MSE between them against what
    noise alone predicts, the latter from the spread of each renderer's passes, at full
    resolution and on block-averaged images (where noise shrinks and a systematic difference
    does not). Also the image means, in standard errors."""
    a = bench.args
    ref = bench.reference()
    key = json.loads(ref.with_name(ref.name.replace("-r0.exr", ".key.json")).read_text())
    ref_passes = [ref.with_name(ref.name.replace(".exr", f"-pass{k}.exr")) for k in range(key["passes"])]
    if key["passes"] < 2 or not all(p.exists() for p in ref_passes):
        sys.exit(f"--check-scene needs the reference's passes: delete {ref} and run again")
    n_pt = 8
    pt_passes = []
    for k in range(n_pt):
        image = bench.out / f"check-pt-{a.check_pt_spp}spp-pass{k}.exr"
        if not image.exists():
            log(f"check: pt pass {k + 1}/{n_pt}, {a.check_pt_spp // n_pt} spp")
            bench.pt_render(image, ["--spp", a.check_pt_spp // n_pt], seed=7000 + k)
        pt_passes.append(image)
    pt_mean = bench.out / f"check-pt-{a.check_pt_spp}spp.exr"
    report = bench.out / "check-analysis.json"
    env = dict(os.environ, DRJIT_LIBLLVM_PATH=bench.libllvm)
    run([venv_python(), __file__, "_analyze", "--a", *pt_passes, "--b", *ref_passes,
         "--mean-a", pt_mean, "--json", report], env=env)
    out = json.loads(report.read_text())
    out["pt_spp"] = a.check_pt_spp
    out["reference_spp"] = key["spp"]
    out["pt_compare"] = bench.compare(pt_mean, ref)
    diff = bench.out / "check-pt-vs-reference.png"
    run([bench.pt, "compare", pt_mean, ref, "--diff", diff], stdout=subprocess.DEVNULL)
    out["diff_image"] = str(diff)
    if a.check_gaussian:
        # mi.cornell_box() as shipped has a gaussian reconstruction filter; pt's is a box.
        log(f"check: Mitsuba cornell_box() with its own gaussian filter at {a.check_gaussian} spp")
        g = bench.mitsuba(f"check-mitsuba-gaussian-{a.check_gaussian}spp", *BASELINE, a.check_gaussian, 1,
                          seed=11, filt="gaussian")
        out["gaussian_spp"] = a.check_gaussian
        out["gaussian_compare"] = bench.compare(Path(g["runs"][0]["image"]), ref)
    return out


def check_report(c: dict) -> str:
    m = c["pt_compare"]
    lines = [
        f"pt {c['pt_spp']} spp (8 passes) against the Mitsuba reference ({c['reference_spp']} spp, "
        f"{c['reference_passes']} passes), pt compare: MSE {m['mse']:.4e}, relMSE {m['relmse']:.4e}",
        "",
        "| image | block (px) | MSE pt vs reference | predicted by noise alone | ratio | ratio's noise (1 sigma) |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for r in c["blocks"]:
        image = r["image"] if r["image"] == "whole" else f"without the light's {c['light_pixels']} px"
        lines.append(f"| {image} | {r['block']} | {r['mse']:.4e} | {r['predicted']:.4e} | {r['ratio']:.3f} "
                     f"| {r['ratio_sigma']:.3f} |")
    li = c["light"]
    lines.append("")
    lines.append(f"the light's {li['pixels']} px summed: pt {li['sum_a']:.2f}, reference {li['sum_b']:.2f}"
                 f" ({li['z']:+.2f} standard errors)")
    lines.append("")
    lines.append("| channel | mean pt | mean reference | difference / its standard error |")
    lines.append("|---|---:|---:|---:|")
    for r in c["means"]:
        lines.append(f"| {r['channel']} | {r['mean_a']:.6f} | {r['mean_b']:.6f} | {r['z']:+.2f} |")
    lines.append("")
    lines.append(f"difference image: {c['diff_image']}")
    if "gaussian_compare" in c:
        g = c["gaussian_compare"]
        lines.append(
            f"Mitsuba cornell_box() with its own gaussian filter, {c['gaussian_spp']} spp, against the box-filtered"
            f" reference: MSE {g['mse']:.4e} (noise alone would give about"
            f" {c['blocks'][0]['variance_b'] * (c['reference_spp'] / c['gaussian_spp'] + 1):.4e})"
        )
    return "\n".join(lines)


def analyze(argv: list) -> None:
    """Runs inside the venv (numpy): the noise-level test of --check-scene."""
    p = argparse.ArgumentParser(prog="peer_bench.py _analyze")
    p.add_argument("--a", nargs="+", required=True, help="independent equal-spp passes of image A")
    p.add_argument("--b", nargs="+", required=True, help="independent equal-spp passes of image B")
    p.add_argument("--mean-a", required=True, help="write A's mean image here")
    p.add_argument("--json", required=True)
    args = p.parse_args(argv)
    import mitsuba as mi
    import numpy as np

    mi.set_variant("scalar_rgb")
    load = lambda f: np.array(mi.Bitmap(str(f)), dtype=np.float64)[..., :3]  # noqa: E731
    A = np.stack([load(f) for f in args.a])
    B = np.stack([load(f) for f in args.b])
    mi.Bitmap(A.mean(axis=0).astype(np.float32)).write(args.mean_a)

    def block(x, k):
        n, h, w, c = x.shape
        return x[:, : h // k * k, : w // k * k].reshape(n, h // k, k, w // k, k, c).mean(axis=(2, 4))

    def noise_test(a, b, label, k):
        """MSE of the mean images against its expectation under noise alone."""
        # The variance of each mean image, value by value, from the spread of its passes.
        va = a.var(axis=0, ddof=1) / len(a)
        vb = b.var(axis=0, ddof=1) / len(b)
        d2 = (a.mean(axis=0) - b.mean(axis=0)) ** 2
        v = va + vb
        # Under noise alone E[d2] = v; the ratio's spread is that of a sum of squared normals
        # (2 v^2 each) and of the variance estimates (2 v^2 / (passes - 1) each).
        var_sum = (2 * v**2).sum() + (2 * va**2 / (len(a) - 1) + 2 * vb**2 / (len(b) - 1)).sum()
        return {"image": label, "block": k, "values": int(v.size), "mse": float(d2.mean()),
                "predicted": float(v.mean()), "ratio": float(d2.mean() / v.mean()),
                "ratio_sigma": float(var_sum**0.5 / v.sum()),
                "variance_a": float(va.mean()), "variance_b": float(vb.mean())}

    # The pixels that see the light, and those beside them (2 px): their per-sample variance
    # (a pixel's coverage of a bright edge) dwarfs the rest's and dominates the full image's MSE.
    light = B.mean(axis=0).max(axis=2) > 2.0
    for _ in range(2):
        light = light | np.roll(light, 1, 0) | np.roll(light, -1, 0) | np.roll(light, 1, 1) | np.roll(light, -1, 1)
    # Zeroed in both images: block averages then compare the rest alone.
    A0, B0 = A.copy(), B.copy()
    A0[:, light], B0[:, light] = 0.0, 0.0
    out = {"a_passes": len(A), "reference_passes": len(B), "light_pixels": int(light.sum()),
           "blocks": [noise_test(A, B, "whole", 1)], "means": []}
    for k in (1, 2, 4, 8, 16, 32):
        out["blocks"].append(noise_test(block(A0, k), block(B0, k), "without the light", k))
    # The light's pixels summed: a larger, smaller or shifted light shows here.
    sa = A[:, light].sum(axis=(1, 2))
    sb = B[:, light].sum(axis=(1, 2))
    se = (sa.var(ddof=1) / len(sa) + sb.var(ddof=1) / len(sb)) ** 0.5
    out["light"] = {"pixels": int(light.sum()), "sum_a": float(sa.mean()), "sum_b": float(sb.mean()),
                    "z": float((sa.mean() - sb.mean()) / se)}
    for c, name in [(slice(0, 3), "all"), (0, "R"), (1, "G"), (2, "B")]:
        ma, mb = A[..., c].reshape(len(A), -1).mean(axis=1), B[..., c].reshape(len(B), -1).mean(axis=1)
        se = (ma.var(ddof=1) / len(ma) + mb.var(ddof=1) / len(mb)) ** 0.5
        out["means"].append({"channel": name, "mean_a": float(ma.mean()), "mean_b": float(mb.mean()),
                             "z": float((ma.mean() - mb.mean()) / se)})
    Path(args.json).write_text(json.dumps(out, indent=1))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--repeat", type=int, default=3, help="runs per configuration; the table shows medians (3)")
    p.add_argument("--spp", type=int, default=64, help="Mitsuba's spp in every configuration (64)")
    p.add_argument("--ref-spp", type=int, default=8192, help="the reference's spp (8192)")
    p.add_argument("--ref-pass-spp", type=int, default=1024, help="the reference renders in passes of at most this (1024)")
    p.add_argument("--threads", type=int, default=2, help="threads of both renderers (2)")
    p.add_argument("--clock", choices=["wall", "cpu"], default="wall",
                   help="wall: wall-clock seconds; cpu: each process's CPU seconds over its threads, "
                        "fair on a machine other work loads (wall)")
    p.add_argument("--pt-variants", nargs="+", default=PT_VARIANTS, metavar="'STAGE [OPTIONS]'",
                   help=f"pt's rows, each a stage and its options (default: {PT_VARIANTS})")
    p.add_argument("--variants", nargs="+", default=VARIANTS, choices=VARIANTS)
    p.add_argument("--samplers", nargs="+", default=SAMPLERS, choices=SAMPLERS)
    p.add_argument("--rr-depth", type=int, default=None,
                   help="Mitsuba's rr_depth (its default 5 if not given)")
    p.add_argument("--check-scene", action="store_true",
                   help="instead of the benchmark, check that pt's cornell matches Mitsuba's cornell_box()")
    p.add_argument("--check-pt-spp", type=int, default=1024, help="pt's spp in --check-scene (1024)")
    p.add_argument("--check-gaussian", type=int, default=1024,
                   help="also render cornell_box() with its gaussian filter at this spp in --check-scene (0: no)")
    p.add_argument("--pt", help="pt binary (default: cargo build --release -p pt-cli, then target/release/pt)")
    p.add_argument("--out-dir", default=str(TARGET / "peer"), help="renders, JSON and table (target/peer)")
    p.add_argument("--install-llvm", action="store_true", help=f"run `{LLVM_INSTALL}` if LLVM 19 is missing")
    a = p.parse_args()

    versions = ensure_venv()
    libllvm = find_libllvm(a.install_llvm)
    bench = Bench(a, versions, libllvm, ensure_pt(a.pt))
    started = time.time()
    if a.check_scene:
        c = run_check(bench)
        (bench.out / "check.json").write_text(json.dumps(c, indent=1))
        print(check_report(c))
    else:
        load_before = os.getloadavg()
        result = run_bench(bench)
        result["load_average_before"] = load_before
        result.update(mitsuba=versions, libllvm=libllvm, args=vars(a), load_average=os.getloadavg())
        (bench.out / "results.json").write_text(json.dumps(result, indent=1))
        t = table(result, a)
        (bench.out / "table.md").write_text(t + "\n")
        print(t)
    log(f"done in {time.time() - started:.0f} s; files in {bench.out}")


# ---------------------------------------------------------------------------------------------
# The Mitsuba worker: runs inside target/peer-venv.


def mitsuba_worker(argv: list) -> None:
    p = argparse.ArgumentParser(prog="peer_bench.py _mitsuba-worker")
    p.add_argument("--variant", required=True)
    p.add_argument("--sampler", required=True)
    p.add_argument("--spp", type=int, required=True)
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--passes", type=int, default=1)
    p.add_argument("--filter", default="box")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--rr-depth", type=int)
    p.add_argument("--warmup-spp", type=int, default=0)
    p.add_argument("--clock", choices=["wall", "cpu"], default="wall")
    p.add_argument("--out-prefix", required=True)
    p.add_argument("--stats", required=True)
    a = p.parse_args(argv)

    import drjit as dr
    import mitsuba as mi

    mi.set_variant(a.variant)
    mi.set_log_level(mi.LogLevel.Warn)
    dr.set_thread_count(a.threads)
    jit = a.variant.startswith(("llvm", "cuda"))
    if jit:
        dr.set_flag(dr.JitFlag.KernelHistory, True)

    d = mi.cornell_box()
    d["integrator"]["max_depth"] = MITSUBA_MAX_DEPTH
    if a.rr_depth is not None:
        d["integrator"]["rr_depth"] = a.rr_depth
    d["sensor"]["sampler"] = {"type": a.sampler, "sample_count": a.spp}
    if a.filter != "gaussian":
        d["sensor"]["film"]["rfilter"] = {"type": a.filter}
    t0 = time.perf_counter()
    scene = mi.load_dict(d)
    load_seconds = time.perf_counter() - t0

    def write(img, path: str) -> None:
        # Mitsuba's EXR writer hangs on a one-thread pool (Mitsuba 3.9.1): lend it two.
        dr.set_thread_count(max(2, a.threads))
        mi.Bitmap(img).write(path)
        dr.set_thread_count(a.threads)

    def render(seed: int, spp: int = a.spp):
        """One image of a.spp spp (the mean of a.passes passes); seconds include everything
        from the start of mi.render to the evaluated image, kernel launches included: wall
        seconds, or with --clock cpu the process's CPU seconds over its threads."""
        clock = time.perf_counter if a.clock == "wall" else lambda: time.process_time() / a.threads
        if jit:
            dr.kernel_history()  # clear
        t = clock()
        acc = None
        for k in range(a.passes):
            img = mi.render(scene, spp=spp, seed=seed * a.passes + k)
            dr.eval(img)
            if a.passes > 1:  # kept for --check-scene's noise estimate; not timed
                dr.sync_thread()
                t_write = clock()
                write(img, f"{a.out_prefix}-r0-pass{k}.exr")
                t += clock() - t_write
            acc = img if acc is None else acc + img
        if a.passes > 1:
            acc = acc / a.passes
        dr.eval(acc)
        dr.sync_thread()
        seconds = clock() - t
        info = {"seconds": seconds}
        if jit:
            h = dr.kernel_history()
            info["jit_compile_ms"] = sum(k.get("codegen_time", 0) + k.get("backend_time", 0) for k in h)
            info["kernel_ms"] = sum(k.get("execution_time", 0) for k in h)
            info["kernels_compiled"] = sum(1 for k in h if k.get("cache_hit") == 0)
        return acc, info

    warm = None
    if a.warmup_spp:
        # The first render traces the integrator and compiles its kernels (cached afterwards);
        # it is not timed. The scalar variant has no JIT; a short one warms its threads.
        _, warm = render(10**6 + a.seed, a.warmup_spp)
    runs = []
    for i in range(a.repeat):
        img, info = render(a.seed + i)
        path = f"{a.out_prefix}-r{i}.exr"
        write(img, path)
        info["image"] = path
        runs.append(info)
        print(f"  {a.variant} {a.sampler} {a.spp} spp x {a.passes} pass(es): {info['seconds']:.3f} s",
              file=sys.stderr, flush=True)
    spp_actual = scene.sensors()[0].sampler().sample_count()  # multijitter may round a.spp up
    Path(a.stats).write_text(json.dumps({
        "variant": a.variant, "sampler": a.sampler, "spp": a.spp, "sampler_sample_count": spp_actual, "passes": a.passes,
        "filter": a.filter, "threads": dr.thread_count(), "mitsuba": mi.__version__, "drjit": dr.__version__,
        "load_seconds": load_seconds, "warmup": warm, "runs": runs,
    }, indent=1))


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "_mitsuba-worker":
        mitsuba_worker(sys.argv[2:])
    elif len(sys.argv) > 1 and sys.argv[1] == "_analyze":
        analyze(sys.argv[2:])
    else:
        main()
