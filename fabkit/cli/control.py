"""`fabkit control solve | babble | train | evaluate | benchmark | check`: the tendon-driven continuum
robot on a design file (TOML) or a preset name (default: chapter-continuum).

JSON on stdout; lengths mm, forces N. Exit codes as `fabkit` (:mod:`fabkit.cli.common`): 0 success,
1 design-rule errors (check) or a solve that did not converge, 2 invalid input (nothing written), 3
an output that cannot be written, 4 an output that could not be made (`build --force`: the rest is
written and not-built.json lists what is missing), 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from fabkit.bundle.writer import check_writable, make_folder, write_file, write_folder
from fabkit.cli.common import EXIT_FAILED, EXIT_OK, emit, numbers, rounded, whole
from fabkit.cli.link import add_build_options, add_check_options
from fabkit.errors import BundleError, UsageError


def _design(spec: str | None):
    """(design, source) from a file or a continuum preset's name (default: chapter-continuum)."""
    from fabkit.params import DEFAULT_PRESETS, ContinuumDesign, load_spec

    return load_spec(spec or DEFAULT_PRESETS["continuum"], ContinuumDesign)


def _robot(spec: str | None):
    from fabkit.control.robot import TendonRobot

    design, source = _design(spec)
    return TendonRobot(design, source=source)


def cmd_solve(args: argparse.Namespace) -> int:
    robot = _robot(args.robot)
    out = Path(args.output) if args.output else None
    if out is not None:
        if out.suffix.lower() != ".png":
            raise UsageError(f"-o: {out.name}: the picture must be a .png")
        check_writable(out)
    if args.tensions is not None:
        res = robot.solve_tensions(robot.checked_tensions(args.tensions, "--tensions"))
        mode = "tension"
    else:
        res = robot.solve_lengths(robot.checked_lengths(args.lengths, "--lengths", pull=args.pull))
        mode = "length"
    data = {
        "robot": robot.source,
        "mode": mode,
        "converged": res.converged,
        "tip_mm": rounded(res.tip_mm),
        "tensions_n": rounded(res.tensions_n),
        "lengths_mm": rounded(res.lengths_mm),
        "slack_mm": rounded(res.slack_mm),
        "rest_lengths_mm": rounded(robot.rest_lengths_mm),
        "iterations": res.iterations,
        "residual": res.residual,
        "reason": res.reason,
        "shape_mm": rounded(res.shape_mm, 4),
    }
    if out is not None:
        from fabkit.control.plots import shape_png

        write_file(
            out,
            shape_png(
                [res.shape_mm],
                [f"tip {rounded(res.tip_mm, 1)} mm"],
                robot.design.tendons.radius,
                title=robot.design.meta.name,
            ),
        )
        data["picture"] = str(out)
    emit(data)
    if not res.converged:
        print(f"fabkit: the solve did not converge: {res.reason}", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


def _cluster(args: argparse.Namespace):
    """The Dask client of the command's --scheduler or --workers, for a with block (None with
    --workers 0: this process)."""
    import contextlib

    from fabkit.cluster import dask_client

    if args.workers == 0 and not args.scheduler:
        return contextlib.nullcontext(None)
    return dask_client(args.scheduler, workers=args.workers or 2)


def cmd_babble(args: argparse.Namespace) -> int:
    from fabkit.control.babble import babble, table_bytes

    robot = _robot(args.robot)
    out = Path(args.output)
    if out.suffix.lower() not in (".parquet", ".csv"):
        raise UsageError(f"-o: {out.name}: the table must be .parquet or .csv")
    check_writable(out)
    with _cluster(args) as cl:
        frame = babble(robot, args.n, seed=args.seed, dask_client=cl, progress=not args.quiet)
    write_file(out, table_bytes(frame, out.suffix))
    emit(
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
    from fabkit.control.learn import calibrate_modulus, read_real_csv, train, with_modulus_factor

    robot = _robot(args.robot)
    table = read_table(args.data)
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
    check_writable(out)
    files = write_folder(out, model.files())
    emit({"output": str(out), "files": files, "modulus_factor": factor, **model.info})
    return EXIT_OK


def cmd_evaluate(args: argparse.Namespace) -> int:
    from fabkit.control.benchmark import evaluate_policies
    from fabkit.control.learn import ControlModel, read_targets

    model = ControlModel.load(args.model)
    targets = read_targets(args.targets)
    plant = _robot(args.robot) if args.stand_in else None
    policies = evaluate_policies(model, targets, plant, seed=args.seed)
    emit({"model": str(args.model), "targets": len(targets), "policies": policies})
    return EXIT_OK


def cmd_benchmark(args: argparse.Namespace) -> int:
    from fabkit.control.benchmark import FULL, QUICK, public, run_benchmark

    size = FULL if args.full else QUICK
    robot = _robot(args.robot)
    folder = Path(args.output)
    if folder.exists() and not folder.is_dir():
        raise BundleError(f"{folder}: exists and is not a folder")
    check_writable(folder)
    with _cluster(args) as cl:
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
    make_folder(folder)
    data = public(report)
    write_file(folder / "benchmark.json", (json.dumps(data, indent=2) + "\n").encode())
    if args.plots:
        from fabkit.control.plots import errors_png

        write_file(folder / "errors.png", errors_png(report["_objects"]["errors"]))
    emit(
        {
            "output": str(folder / "benchmark.json"),
            **{k: data[k] for k in ("inverse", "A_open", "A", "B", "C")},
        }
    )
    return EXIT_OK


_positive = whole(1, 10_000_000)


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
    group.add_argument("--tensions", type=numbers(), help="tendon tensions, N (e.g. '2,0,0,0')")
    group.add_argument(
        "--lengths", type=numbers(), help="tendon lengths l_i, mm (with --pull: pulls from the rest lengths)"
    )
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

    # check and build are `fabkit check` and `fabkit build`, on a continuum robot's design
    def continuum_design(p):
        p.add_argument(
            "file",
            nargs="?",
            metavar="robot",
            help="design file (TOML) or preset name (default: chapter-continuum)",
        )
        p.set_defaults(preset=None, kind="continuum")
        return p

    add_check_options(continuum_design(csub.add_parser("check", help="the CR design rules")))
    add_build_options(
        continuum_design(
            csub.add_parser(
                "build", help="the printed parts, plates, BOM and guide (default: output/<design>/)"
            )
        )
    )
