"""`fabkit control solve | babble | train | evaluate | benchmark | check`: the tendon-driven continuum
robot on a design file (TOML) or a preset name (default: chapter-continuum).

JSON on stdout; lengths mm, forces N. Exit codes as `fabkit`: 0 success, 1 design-rule errors (check)
or a solve that did not converge, 2 invalid input (nothing written), 3 an output that cannot be
written, 4 an output that could not be made (`build --force`: the rest is written and
not-built.json lists what is missing), 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

EXIT_OK, EXIT_FAILED, EXIT_INPUT, EXIT_OUTPUT, EXIT_BUILD = 0, 1, 2, 3, 4


class ControlInputError(ValueError):
    """Bad input to a control command (exit 2)."""


def _design(spec: str | None):
    """(design, source) from a file or a continuum preset's name (default: chapter-continuum)."""
    from fabkit.params import DEFAULT_PRESETS, ContinuumDesign, load_spec

    return load_spec(spec or DEFAULT_PRESETS["continuum"], ContinuumDesign)


def _robot(spec: str | None):
    from fabkit.control.robot import TendonRobot

    design, source = _design(spec)
    return TendonRobot(design, source=source)


def _emit(data: dict) -> None:
    sys.stdout.write(json.dumps(data, indent=2) + "\n")


def _round(values: Any, digits: int = 6) -> Any:
    import numpy as np

    return np.round(np.asarray(values, float), digits).tolist()


def _atomic_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.partial-{os.getpid()}")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OSError(f"{path}: cannot write ({exc.strerror})") from None


def _check_output_dir(path: Path) -> None:
    parent = path.parent if path.parent != Path("") else Path(".")
    if not parent.is_dir():
        raise OSError(f"{path}: the folder {parent} does not exist")


def _values(text: str, name: str, count: int) -> list[float]:
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise ControlInputError(f"{name}: {text!r} is not a list of numbers") from None
    if len(values) != count:
        raise ControlInputError(f"{name}: {len(values)} values given; the robot has {count} tendons")
    for v in values:
        if not math.isfinite(v) or abs(v) > 1e6:
            raise ControlInputError(f"{name}: {v} is not a finite value within +-1e6")
    return values


def cmd_solve(args: argparse.Namespace) -> int:
    robot = _robot(args.robot)
    limit = robot.model.max_tension
    out = Path(args.output) if args.output else None
    if out is not None:
        if out.suffix.lower() != ".png":
            raise ControlInputError(f"-o: {out.name}: the picture must be a .png")
        _check_output_dir(out)
    if args.tensions is not None:
        tau = _values(args.tensions, "--tensions", robot.tendons)
        for v in tau:
            if v < 0 or v > limit:
                raise ControlInputError(
                    f"--tensions: {v:g} N must be within 0 and tendons.max_tension ({limit:g} N)"
                )
        res = robot.solve_tensions(tau)
        mode = "tension"
    else:
        if args.pull:
            pull = _values(args.lengths, "--lengths", robot.tendons)
            lengths = robot.rest_lengths_mm - pull
        else:
            lengths = _values(args.lengths, "--lengths", robot.tendons)
        import numpy as np

        rest = robot.rest_lengths_mm
        low = rest - robot.model.length_mm * 0.5
        if np.any(np.asarray(lengths) < low) or np.any(np.asarray(lengths) > rest + robot.model.length_mm):
            raise ControlInputError(
                f"--lengths: {np.round(lengths, 3).tolist()} mm outside "
                f"{low[0]:g}..{rest[0] + robot.model.length_mm:g} mm (rest lengths "
                f"{rest[0]:.3f} mm)"
            )
        res = robot.solve_lengths(lengths)
        mode = "length"
    data = {
        "robot": robot.source,
        "mode": mode,
        "converged": res.converged,
        "tip_mm": _round(res.tip_mm),
        "tensions_n": _round(res.tensions_n),
        "lengths_mm": _round(res.lengths_mm),
        "slack_mm": _round(res.slack_mm),
        "rest_lengths_mm": _round(robot.rest_lengths_mm),
        "iterations": res.iterations,
        "residual": res.residual,
        "reason": res.reason,
        "shape_mm": _round(res.shape_mm, 4),
    }
    if out is not None:
        from fabkit.control.plots import shape_png

        _atomic_bytes(
            out,
            shape_png(
                [res.shape_mm],
                [f"tip {_round(res.tip_mm, 1)} mm"],
                robot.design.tendons.radius,
                title=robot.design.meta.name,
            ),
        )
        data["picture"] = str(out)
    _emit(data)
    if not res.converged:
        print(f"fabkit: the solve did not converge: {res.reason}", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


def _client(args: argparse.Namespace):
    from fabkit.control.babble import client

    if args.workers == 0 and not args.scheduler:
        return None
    return client(args.scheduler, workers=args.workers or 2)


def cmd_babble(args: argparse.Namespace) -> int:
    from fabkit.control.babble import babble, write_table

    robot = _robot(args.robot)
    out = Path(args.output)
    if out.suffix.lower() not in (".parquet", ".csv"):
        raise ControlInputError(f"-o: {out.name}: the table must be .parquet or .csv")
    _check_output_dir(out)
    cl = _client(args)
    try:
        frame = babble(robot, args.n, seed=args.seed, dask_client=cl, progress=not args.quiet)
    finally:
        if cl is not None:
            cl.close()
            if not args.scheduler:
                cl.cluster.close()
    write_table(frame, out)
    _emit(
        {
            "output": str(out),
            "samples": int(len(frame)),
            "converged": int(frame["converged"].sum()),
            "columns": list(frame.columns),
        }
    )
    return EXIT_OK


def cmd_train(args: argparse.Namespace) -> int:
    from fabkit.control.babble import read_table
    from fabkit.control.learn import DataError, calibrate_modulus, read_real_csv, train, with_modulus_factor

    robot = _robot(args.robot)
    try:
        table = read_table(args.data)
    except (OSError, ValueError) as exc:
        raise DataError(f"{args.data}: cannot read the table ({exc})") from None
    lengths, tips, _ = read_real_csv(args.real, robot.tendons)
    factor = 1.0
    if args.calibrate > 0:
        factor, rms = calibrate_modulus(robot, lengths[: args.calibrate], tips[: args.calibrate])
        print(
            f"fabkit: calibrated E x {factor:.4f} (rms {rms:.2f} mm); the babbling table should come "
            "from the calibrated model",
            file=sys.stderr,
        )
    sim = with_modulus_factor(robot, factor)
    model = train(sim, table, lengths, tips, modulus_factor=factor, seed=args.seed, max_iter=args.max_iter)
    out = Path(args.output)
    _check_output_dir(out)
    files = model.save(out)
    _emit({"output": str(out), "files": files, "modulus_factor": factor, **model.info})
    return EXIT_OK


def cmd_evaluate(args: argparse.Namespace) -> int:
    import numpy as np
    import pandas as pd

    from fabkit.control.learn import ControlModel, DataError

    model = ControlModel.load(args.model)
    try:
        targets_frame = pd.read_csv(args.targets)
    except (OSError, ValueError) as exc:
        raise DataError(f"{args.targets}: cannot read the CSV ({exc})") from None
    missing = [c for c in ("x_mm", "y_mm", "z_mm") if c not in targets_frame.columns]
    if missing:
        raise DataError(f"{args.targets}: missing column(s) {', '.join(missing)}")
    targets = targets_frame[["x_mm", "y_mm", "z_mm"]].to_numpy(float)
    if not np.all(np.isfinite(targets)):
        raise DataError(f"{args.targets}: the targets must be finite numbers")
    sim = model.sim
    home = sim.solve_batch(sim.rest_lengths_mm[None], mode="length").tip_mm
    current = np.repeat(home, len(targets), 0)
    out: dict[str, Any] = {"model": str(args.model), "targets": len(targets), "policies": {}}
    plant = None
    if args.stand_in:
        from fabkit.control.benchmark import STAND_IN, TrackedRobot, stand_in_robot

        plant = TrackedRobot(
            stand_in_robot(_robot(args.robot), STAND_IN), STAND_IN.noise_mm, np.random.default_rng(args.seed)
        )
        current = np.repeat(plant(plant.robot.rest_lengths_mm[None]), len(targets), 0)
    commands = {
        "inverse": model.policy_inverse(targets, current),
        "A_open": model.policy_a(targets, current)[0],
        "B": model.policy_b(targets, current),
    }
    if plant is not None:
        commands["A"] = model.policy_a(targets, current, plant)[0]
        commands["C"] = model.policy_c(targets, current, plant)[0]
    for name, cmd in commands.items():
        sol = sim.solve_batch(cmd, mode="length")
        predicted = sol.tip_mm - model.gp_error(cmd, sol.tip_mm)  # the model's idea of the real tip
        entry: dict[str, Any] = {
            "lengths_mm": _round(cmd, 4),
            "predicted_error_mm": _round(np.linalg.norm(predicted - targets, axis=1), 4),
        }
        if plant is not None:
            err = np.linalg.norm(plant.true_tips(cmd) - targets, axis=1)
            entry.update(
                error_mm=_round(err, 4), mean_mm=float(err.mean()), p90_mm=float(np.percentile(err, 90))
            )
        out["policies"][name] = entry
    _emit(out)
    return EXIT_OK


def cmd_benchmark(args: argparse.Namespace) -> int:
    from fabkit.control.benchmark import FULL, QUICK, public, run_benchmark

    size = FULL if args.full else QUICK
    robot = _robot(args.robot)
    folder = Path(args.output)
    if folder.exists() and not folder.is_dir():
        raise OSError(f"{folder}: exists and is not a folder")
    _check_output_dir(folder)
    cl = _client(args)
    try:
        report = run_benchmark(
            robot,
            n_sim=args.n or size["n_sim"],
            n_real=args.real,
            n_targets=args.targets,
            seed=args.seed,
            dask_client=cl,
            progress=not args.quiet,
            max_iter=args.max_iter or size["max_iter"],
            log=None if args.quiet else (lambda m: print(f"fabkit: {m}", file=sys.stderr)),
        )
    finally:
        if cl is not None:
            cl.close()
            if not args.scheduler:
                cl.cluster.close()
    folder.mkdir(exist_ok=True)
    data = public(report)
    _atomic_bytes(folder / "benchmark.json", (json.dumps(data, indent=2) + "\n").encode())
    if args.plots:
        from fabkit.control.plots import errors_png

        _atomic_bytes(folder / "errors.png", errors_png(report["_objects"]["errors"]))
    _emit(
        {
            "output": str(folder / "benchmark.json"),
            **{k: data[k] for k in ("inverse", "A_open", "A", "B", "C")},
        }
    )
    return EXIT_OK


def cmd_check(args: argparse.Namespace) -> int:
    from fabkit.checks import check_design
    from fabkit.checks.formats import report_dict

    design, source = _design(args.robot)
    report = check_design(design)
    _emit(report_dict(report, source))
    return EXIT_OK if report.ok else EXIT_FAILED


def cmd_build(args: argparse.Namespace) -> int:
    """The continuum robot's fabrication bundle, through the same bundle as the link's: exit codes,
    atomic writing and ``--force`` as `fabkit build` (every output that can be made is written,
    the others named and listed in not-built.json, exit 4)."""
    import time

    from fabkit.bundle import build
    from fabkit.checks import check_design
    from fabkit.checks.formats import report_text
    from fabkit.errors import PartialBuildError

    design, source = _design(args.robot)
    report = check_design(design)
    if not report.ok and not args.force:
        sys.stderr.write(report_text(report, source))
        print("fabkit: design-rule errors; nothing written (use --force to build anyway)", file=sys.stderr)
        return EXIT_FAILED
    target = Path(args.output) if args.output else Path("output") / design.meta.name
    started = time.perf_counter()

    def progress(step: str) -> None:
        if not args.quiet:
            print(f"  [{time.perf_counter() - started:6.1f} s] {step}", file=sys.stderr)

    if not args.quiet:
        print(f"fabkit: building {design.meta.name} into {target}", file=sys.stderr)
    groups = args.only or ("core", "print", "docs")
    partial: PartialBuildError | None = None
    try:
        written = build(
            design,
            source,
            target,
            groups=groups,
            progress=progress,
            report=report,
            notice=lambda message: print(message, file=sys.stderr),
            keep_going=args.force,
        )
    except PartialBuildError as exc:  # --force: the bundle holds everything that could be made
        partial, written = exc, exc.written
    width = max(len(p.path) for p in written)
    print(f"{'file':<{width}}  {'role':<16} {'bytes':>10}")
    for p in sorted(written, key=lambda p: p.path):
        print(f"{p.path:<{width}}  {p.role:<16} {len(p.data):>10}")
    print(f"{len(written)} files in {target} ({time.perf_counter() - started:.1f} s)")
    if partial is not None:
        print(f"fabkit: {partial}", file=sys.stderr)
        return EXIT_BUILD
    return EXIT_OK


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not 1 <= value <= 10_000_000:
        raise argparse.ArgumentTypeError(f"{value} must be within 1 and 10000000")
    return value


def add_control_commands(sub) -> None:
    """Hook `fabkit control ...` into the `fabkit` parser's subcommands."""
    control = sub.add_parser("control", help="the tendon-driven continuum robot: model, learning, control")
    csub = control.add_subparsers(dest="control_command", required=True, parser_class=type(control))

    def with_robot(p):
        p.add_argument(
            "robot", nargs="?", help="design file (TOML) or preset name (default: chapter-continuum)"
        )
        return p

    def with_engine(p):
        p.add_argument("--scheduler", help="address of a Dask scheduler (default: a local cluster)")
        p.add_argument(
            "--workers",
            type=int,
            default=2,
            choices=range(0, 65),
            metavar="N",
            help="local cluster workers (0: no cluster, this process)",
        )
        p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
        return p

    p = with_robot(csub.add_parser("solve", help="shape and tip for tendon tensions or lengths"))
    group = p.add_mutually_exclusive_group(required=True)
    group.add_argument("--tensions", help="tendon tensions, N (e.g. '2,0,0,0')")
    group.add_argument("--lengths", help="tendon lengths l_i, mm (with --pull: pulls from the rest lengths)")
    p.add_argument("--pull", action="store_true", help="--lengths are pulls (mm) from the rest lengths")
    p.add_argument("-o", "--output", help="a picture of the shape (.png)")
    p.set_defaults(func=cmd_solve)

    p = with_engine(with_robot(csub.add_parser("babble", help="motor babbling on the model, as a table")))
    p.add_argument("-n", type=_positive, default=10_000, help="samples (default 10000)")
    p.add_argument("-o", "--output", required=True, help="table: .parquet (or .csv)")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=cmd_babble)

    p = csub.add_parser("train", help="networks, GP error model and policy B from babbling and real data")
    p.add_argument("data", help="babbling table (.parquet or .csv)")
    p.add_argument("--real", required=True, help="real samples, CSV (L1_mm.., x_mm, y_mm, z_mm)")
    p.add_argument("--robot", help="design file or preset (default: chapter-continuum)")
    p.add_argument(
        "--calibrate",
        type=int,
        default=0,
        metavar="N",
        help="calibrate E on the first N real samples first (0: no)",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-iter", type=_positive, default=400, help="training epochs at most")
    p.add_argument("-o", "--output", required=True, help="model folder")
    p.set_defaults(func=cmd_train)

    p = csub.add_parser("evaluate", help="run the policies on targets")
    p.add_argument("model", help="model folder written by `fabkit control train`")
    p.add_argument("--targets", required=True, help="targets, CSV (x_mm, y_mm, z_mm)")
    p.add_argument(
        "--stand-in",
        action="store_true",
        help="drive the benchmark's stand-in robot (closed loop, true errors)",
    )
    p.add_argument("--robot", help="design file or preset for --stand-in")
    p.add_argument("--seed", type=int, default=0)
    p.set_defaults(func=cmd_evaluate)

    p = with_engine(with_robot(csub.add_parser("benchmark", help="the sim-to-real benchmark")))
    p.add_argument("-o", "--output", required=True, help="folder for benchmark.json")
    p.add_argument("--full", action="store_true", help="the full benchmark: 10000 samples, 400 epochs")
    p.add_argument("-n", type=_positive, default=None, help="simulated samples (default 3000; --full 10000)")
    p.add_argument("--real", type=_positive, default=100, help="real (stand-in) samples (default 100)")
    p.add_argument("--targets", type=_positive, default=50, help="held-out targets (default 50)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--max-iter", type=_positive, default=None, help="training epochs at most (default 200; --full 400)"
    )
    p.add_argument("--plots", action="store_true", help="also write errors.png")
    p.set_defaults(func=cmd_benchmark)

    p = with_robot(csub.add_parser("check", help="the CR design rules"))
    p.set_defaults(func=cmd_check)

    p = with_robot(
        csub.add_parser("build", help="the printed parts, plates, BOM and guide (default: output/<design>/)")
    )
    p.add_argument("-o", "--output", help="bundle folder (default: output/<design name>)")
    p.add_argument(
        "--force",
        action="store_true",
        help="build despite design-rule errors: write every output that can be made and name "
        "the others (stderr, not-built.json; exit 4 when an output is missing)",
    )
    p.add_argument(
        "--only",
        action="append",
        choices=["core", "print", "docs"],
        help="build only these groups (repeatable); drc.json, parameters.toml and manifest.json always",
    )
    p.add_argument("-q", "--quiet", action="store_true", help="no progress messages")
    p.set_defaults(func=cmd_build)
