"""The ``fxray`` command: render scenes with either model or the simulated hardware, compare images, list the shipped scenes."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import numpy.typing as npt

from fxray import argtypes, fixed, image, metrics, ref, scene
from fxray.image import Render


def _progress(label: str) -> fixed.render.Progress:
    def show(done: int, total: int) -> None:
        width = 30
        k = width * done // total
        sys.stderr.write(f"\r{label} [{'#' * k}{'.' * (width - k)}] {100 * done // total:3d}%")
        if done == total:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return show


def render_model(model: str, sc: scene.Scene, show_progress: bool = False) -> Render:
    """Render with ``ref``, ``fixed`` (stable build) or ``fixed-seed`` (pure Q14.13 build)."""
    if model == "ref":
        return ref.render(sc)
    num = scene.SEED if model == "fixed-seed" else scene.STABLE
    return fixed.render_scene(sc, num, _progress(model) if show_progress else None)


MODELS = ("ref", "fixed", "fixed-seed")


class CliError(Exception):
    """A bad command-line value or file; the message names it."""


def _scene_arg(args: argparse.Namespace) -> scene.Scene:
    sc = scene.load_any(args.scene)
    if args.size:
        w, h = args.size
        try:
            sc = sc.with_resolution(w, h)
        except scene.SceneError as e:
            raise scene.SceneError(f"--size {w}x{h}: {e}") from None
    return sc


def _save(rgb: npt.NDArray[np.uint8], path: str, option: str) -> None:
    """Write a PNG; an OSError names the option and the file."""
    try:
        image.save_png(rgb, path)
    except OSError as e:
        raise CliError(f"{option} {path}: cannot write: {getattr(e, 'strerror', None) or e}") from None


def _load(path: str) -> npt.NDArray[np.uint8]:
    try:
        return image.load_png(path)
    except FileNotFoundError:
        raise CliError(f"{path}: no such file (compare takes two PNG files, or two models with --scene)") from None
    except (OSError, ValueError) as e:
        raise CliError(f"{path}: cannot read as an image: {getattr(e, 'strerror', None) or e}") from None


def _check_output(path: str | None, option: str) -> None:
    """Fail before a long render if an output file cannot be created (its folder is missing)."""
    if path is not None and not Path(path).absolute().parent.is_dir():
        raise CliError(f"{option} {path}: no folder {str(Path(path).parent)!r} to write into")


def cmd_render(args: argparse.Namespace) -> int:
    sc = _scene_arg(args)
    _check_output(args.output, "-o")
    _check_output(args.ids, "--ids")
    t0 = time.perf_counter()
    r = render_model(args.model, sc, show_progress=not args.quiet)
    dt = time.perf_counter() - t0
    _save(r.rgb, args.output, "-o")
    if args.ids:
        _save(image.id_colors(r.ids), args.ids, "--ids")
    print(f"{args.model}: {sc.width}x{sc.height} in {dt:.2f} s -> {args.output}")
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    if args.scene:
        sc = _scene_arg(args)
        ra, rb = (render_model(m, sc) for m in (args.a, args.b))
        m = metrics.compare(ra.rgb, rb.rgb, ra.ids, rb.ids)
    else:
        if args.size:
            raise CliError("--size: only with --scene (PNG files are compared at their own size)")
        a, b = _load(args.a), _load(args.b)
        if a.shape != b.shape:
            raise CliError(f"{args.a} is {a.shape[1]}x{a.shape[0]}, {args.b} is {b.shape[1]}x{b.shape[0]}: "
                           "images of the same size are needed")
        m = metrics.compare(a, b)
    print(m.row())
    return 0


def cmd_sim(args: argparse.Namespace) -> int:
    import dataclasses

    from fxray import sim
    from fxray.sim import build
    from fxray.sim.device import SimDevice

    sc = _scene_arg(args)
    if args.depth is not None:
        sc = dataclasses.replace(sc, max_depth=args.depth)
        try:
            scene.validate(sc)
        except scene.SceneError as e:
            raise scene.SceneError(f"--depth {args.depth}: {e}") from None
    _check_output(args.output, "-o")
    print(f"simulated device (fxray:sys:raytracer in Verilator, NPIPE={args.npipe}): {args.frames} frame(s) of "
          f"{sc.width}x{sc.height}, max depth {sc.max_depth}, memory waitrequest p={args.wait_p} seed {args.seed}",
          flush=True)
    t0 = time.perf_counter()
    exe = build.simdev(npipe=args.npipe, max_w=sc.width if sc.width > 480 else None, progress=True,
                       verbose=args.verbose)
    t_build = time.perf_counter() - t0
    words = scene.encode_csr(sc)
    want = render_model("fixed", sc)
    ok = True
    last = None
    tty = sys.stderr.isatty()
    with SimDevice(npipe=args.npipe, seed=args.seed, wait_p=args.wait_p, exe=exe) as dev:
        t_sim0 = time.perf_counter()
        for i in range(args.frames):
            t1 = time.perf_counter()
            shown = [0.0]

            def progress(cycles: int, done: int, rows: int, t1: float = t1, i: int = i) -> None:
                dt = time.perf_counter() - t1
                if not tty and dt - shown[0] < 10:
                    return
                shown[0] = dt
                rate = cycles / dt if dt > 0 else 0.0
                left = dt * (rows - done) / done if done else float("nan")
                msg = (f"frame {i}: {done}/{rows} rows, {cycles:,} cycles, {rate:,.0f} cycles/s, "
                       f"about {left:.0f} s left")
                sys.stderr.write(("\r" + msg + "    ") if tty else msg + "\n")
                sys.stderr.flush()

            dev.load_scene(words)
            dev.kick()
            done = dev.wait_done(progress=progress)
            rgb = dev.read_frame(done.slot)
            wall = time.perf_counter() - t1
            if tty:
                sys.stderr.write("\r" + " " * 79 + "\r")
            diff = int((rgb != want.rgb).any(axis=2).sum())
            ok = ok and diff == 0 and not done.dma_err
            print(f"frame {i}: slot {done.slot}  {done.cycles:,} cycles = {sim.CLOCK_HZ / done.cycles:.2f} FPS at "
                  f"50 MHz  ({done.cycles / wall:,.0f} cycles/s simulated, {wall:.1f} s)  bit-identical to "
                  f"fxray.fixed.render: {'yes' if diff == 0 else f'NO ({diff} pixels differ)'}"
                  f"{'  DMA_STATUS.ERR set' if done.dma_err else ''}", flush=True)
            last = rgb
        t_sim = time.perf_counter() - t_sim0
    r = ref.render(sc)
    m = metrics.compare(r.rgb, last, r.ids, want.ids)
    print(f"vs float64 reference (fxray.ref): {m.row()}  (IDs: the fixed model's primary hits)")
    print(f"wall time: build {t_build:.1f} s ({'cached' if t_build < 10 else 'built'}), simulation {t_sim:.1f} s")
    _save(last, args.output, "-o")
    print(f"-> {args.output}")
    return 0 if ok else 1


def cmd_scenes(args: argparse.Namespace) -> int:
    for name in scene.builtin_names():
        first = scene.builtin(name).description.splitlines()
        print(f"{name:16s} {first[0] if first else ''}")
    return 0


def cmd_serve(args: argparse.Namespace) -> int:
    from fxray.serve import backends, protocol, server

    sc = _scene_arg(args)
    try:
        be = backends.open_backend(args.backend, args.device, args.max_size[0] if args.max_size else None)
    except OSError as e:
        raise CliError(f"--backend {args.backend}: {e}") from None
    max_w = min(be.max_width, args.max_size[0]) if args.max_size else be.max_width
    if sc.width > max_w:
        raise CliError(f"--size {sc.width}x{sc.height}: wider than the server's maximum width {max_w}")
    limits = protocol.Limits(max_width=max_w, rate=args.rate, burst=max(1, int(args.rate)))
    srv = server.Server(be, sc, limits=limits, encoding_default=args.encoding, pipeline=not args.no_pipeline)
    server.serve(srv, args.host, args.port)
    return 0


def cmd_client(args: argparse.Namespace) -> int:
    from fxray import client

    return client.main(args)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="fxray", description="fxray golden models: render and compare frames")
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("render", help="render a scene to PNG")
    r.add_argument("--model", choices=MODELS, default="fixed")
    r.add_argument("--scene", default="demo", help="scene file (.toml) or built-in name (see 'fxray scenes')")
    r.add_argument("--size", type=argtypes.size, help="override the resolution, WxH (4:3)")
    r.add_argument("-o", "--output", required=True, help="output PNG")
    r.add_argument("--ids", help="also write the object-ID map as a false-colour PNG")
    r.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    r.set_defaults(func=cmd_render)
    c = sub.add_parser("compare", help="metrics of image B against A (PNG files, or two models with --scene)")
    c.add_argument("a", help="PNG file, or a model name with --scene")
    c.add_argument("b", help="PNG file, or a model name with --scene")
    c.add_argument("--scene", help="render the scene with models A and B and compare (adds the ID mismatch)")
    c.add_argument("--size", type=argtypes.size, help="override the resolution, WxH (4:3)")
    c.set_defaults(func=cmd_compare)
    m = sub.add_parser("sim", help="render on the simulated hardware (Verilator, fxray:sys:raytracer) to PNG")
    m.add_argument("--scene", default="demo", help="scene file (.toml) or built-in name (see 'fxray scenes')")
    m.add_argument("--size", type=argtypes.size, help="override the resolution, WxH (4:3)")
    m.add_argument("--depth", type=argtypes.nonneg_int,
                   help=f"override the maximum reflection depth (0..{scene.DEPTH_MAX})")
    m.add_argument("--frames", type=argtypes.pos_int, default=1, help="frames rendered back to back (slots alternate)")
    m.add_argument("--seed", type=argtypes.any_int, default=1, help="seed of the memory model's random waitrequest")
    m.add_argument("--wait-p", type=argtypes.probability, default=0.3,
                   help="waitrequest probability per cycle, 0..1 (default 0.3)")
    m.add_argument("--npipe", type=argtypes.pos_int, default=4, help="ray pipes of the core (default 4)")
    m.add_argument("-o", "--output", required=True, help="output PNG (the last frame)")
    m.add_argument("-v", "--verbose", action="store_true", help="show the Verilator and compiler output")
    m.set_defaults(func=cmd_sim)
    v = sub.add_parser("serve", help="the interactive renderer: frame server with the browser client page")
    v.add_argument("--backend", choices=("hw", "sim", "model", "ref"), default="model",
                   help="hw: libfxray (/dev/raytracer); sim: the simulated device; model: fxray.fixed; ref: float64")
    v.add_argument("--device", help="hw backend: the device (default /dev/raytracer; 'sim' or 'model': libfxray's "
                   "simulated devices)")
    v.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1: this machine only)")
    v.add_argument("--port", type=argtypes.nonneg_int, default=8080, help="TCP port (0: any free port)")
    v.add_argument("--scene", default="demo", help="the scene clients start from (file or built-in name)")
    v.add_argument("--size", type=argtypes.size, help="its resolution, WxH (4:3)")
    v.add_argument("--max-size", type=argtypes.size, help="the largest frame clients may ask for (default: the "
                   "backend's, 480x360 on the hardware)")
    v.add_argument("--encoding", choices=("rgb", "rgba", "png", "jpeg"), default="rgb",
                   help="frame encoding unless a client asks for another (docs/protocol.md)")
    v.add_argument("--rate", type=argtypes.pos_int, default=120, help="messages per second per connection")
    v.add_argument("--no-pipeline", action="store_true", help="send each frame before rendering the next")
    v.set_defaults(func=cmd_serve)
    k = sub.add_parser("client", help="command-line client of 'fxray serve': frames to PNG, timings")
    from fxray import client as _client

    _client.add_arguments(k)
    k.set_defaults(func=cmd_client)
    s = sub.add_parser("scenes", help="list the built-in scenes")
    s.set_defaults(func=cmd_scenes)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``fxray`` command."""
    args = build_parser().parse_args(argv)
    if args.cmd == "compare" and args.scene and not {args.a, args.b} <= set(MODELS):
        print(f"fxray compare --scene: A and B must be models ({', '.join(MODELS)})", file=sys.stderr)
        return 2
    try:
        return int(args.func(args))
    except (scene.SceneError, CliError, OSError) as e:
        print(f"fxray {args.cmd}: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
