"""Command-line interface: ``medaextra`` / ``python -m medaextra``.

:func:`build_parser` defines the commands; each is a function of :mod:`medaextra.commands` (``book-cache``:
of :mod:`medaextra.bookcache`) that takes the parsed arguments and returns an exit code.
Bad input is refused before any work is done: options are parsed by typed, bounded parsers
(argparse then prints the usage and one error line naming the option), output paths are checked
before a simulation starts (:func:`medaextra.paths.check_output`; an existing file is replaced only
with ``--force``), and errors found later print one line ``medaextra COMMAND: error: ...`` to stderr.
All of these exit with status 2, without a traceback. Ctrl-C and SIGTERM stop the command and its
worker processes (status 130 and 143); a reader that closes the pipe (``| head``) stops the command
quietly (status 141, as after SIGPIPE). JSON output is strict: NaN and infinity are printed as null.
"""

from __future__ import annotations

import argparse
import math
import sys

from medaextra import __version__, commands
from medaextra.validation import MAX_SECONDS


def _number(low: float | None = None, high: float | None = None, integer: bool = False, low_open: bool = False):
    """An argparse ``type``: a finite number (an integer with ``integer``) within the bounds."""
    def parse(text: str):
        try:
            value = int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {'an integer' if integer else 'a number'}") from None
        if not integer and not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
        too_low = low is not None and (value <= low if low_open else value < low)
        if too_low or (high is not None and value > high):
            lo = "" if low is None else (f"> {low:g}" if low_open else f">= {low:g}")
            hi = "" if high is None else f"<= {high:g}"
            raise argparse.ArgumentTypeError(f"{text!r} is out of range: must be {' and '.join(x for x in (lo, hi) if x)}")
        return value
    parse.__name__ = "integer" if integer else "number"
    return parse


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand; the choices of presets, feedback rules and grounds
    come from their registries (a new one is one entry there)."""
    from medaextra.control.feedback import RULES
    from medaextra.control.presets import MECHANISMS, PRESETS
    from medaextra.sim.terrain import TERRAINS

    parser = argparse.ArgumentParser(
        prog="medaextra",
        description="The MedaExtra stick-insect robot thesis, reproducible: data, robot, controller, experiments.",
    )
    parser.add_argument("--version", action="version", version=f"medaextra {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("morphology", help="robot geometry (5x insect) and mass models")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=commands.cmd_morphology)

    p = sub.add_parser("env", help="package versions and git commit")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=commands.cmd_env)

    p = sub.add_parser("fingerprint", help="sha256 of the package sources, lock file and data (the cache key)")
    p.add_argument("--files", action="store_true", help="list the files it covers first")
    p.add_argument("--module", action="append", default=None, metavar="MODULE",
                   help="only the sources of this module and all it imports (repeatable), as a result cache keys "
                        "them, e.g. medaextra.experiments.selforg")
    p.set_defaults(func=commands.cmd_fingerprint)

    p = sub.add_parser("book-cache", help="before a book build: drop from Jupyter Book's cache the notebooks whose "
                                          "imported modules, data or lock file changed, and say which and why")
    p.add_argument("--toc", default="_toc.yml", help="the book's table of contents (default _toc.yml)")
    p.add_argument("--cache", default="_build/.jupyter_cache",
                   help="the Jupyter cache (default _build/.jupyter_cache)")
    p.add_argument("--fingerprints", default=None,
                   help="each notebook's fingerprint at the last build (default: _build/.fingerprints.json "
                        "beside --toc)")
    p.add_argument("--dry-run", action="store_true", help="only say what would be re-executed; change nothing")
    p.set_defaults(func=_book_cache)

    p = sub.add_parser("traces", help="Kiel foot traces: summary of a recording, synthetic stand-in")
    tr_sub = p.add_subparsers(dest="traces_command", metavar="ACTION", required=True)
    q = tr_sub.add_parser("summary", help="per right leg: stride, lift, lateral excursion, swing, duty factor")
    q.add_argument("dir", nargs="?", default=None,
                   help="folder of Tracker1..6.txt (default: $MEDAEXTRA_KIEL_DIR or the synthetic stand-in)")
    q.add_argument("--json", action="store_true", help="print a JSON list, one object per right leg")
    q.set_defaults(func=commands.cmd_traces_summary)
    q = tr_sub.add_parser("synthesize", help="regenerate the synthetic stand-in (bit-identical on one machine)")
    q.add_argument("--out", default=None,
                   help="write into this folder instead of data/kiel/synthetic (created if its parent exists; "
                        "manifest untouched)")
    q.add_argument("--seed", type=_number(0, 2**63 - 1, integer=True), default=None,
                   help="generator seed (default: the shipped one)")
    q.add_argument("--force", action="store_true",
                   help="replace files that hold other content (in --out, or the shipped stand-in and its manifest "
                        "rows; regenerating the shipped set with its own seed needs no --force: the files stay identical)")
    q.set_defaults(func=commands.cmd_traces_synthesize)

    p = sub.add_parser("cpg", help="the SO(2) central pattern generator")
    cpg_sub = p.add_subparsers(dest="cpg_command", metavar="ACTION", required=True)
    q = cpg_sub.add_parser("period", help="period of the free-running limit cycle, in control steps")
    q.add_argument("--mi", type=_number(-0.17, 1.0), default=0.1, help="modulatory input MI (default 0.1)")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(func=commands.cmd_cpg_period)

    p = sub.add_parser("rbf", help="the RBF premotor networks: training, benchmark")
    rbf_sub = p.add_subparsers(dest="rbf_command", metavar="ACTION", required=True)
    q = rbf_sub.add_parser("train", help="train the presets' networks; RMSE of delta rule and closed form")
    q.add_argument("--preset", choices=("thesis", "corrected", "both"), default="both")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.add_argument("--write", action="store_true",
                   help="regenerate data/derived/rbf_*.npz from the synthetic stand-in (updates the manifest)")
    q.add_argument("--out", default=None, help="also save the trained networks (.npz) into this folder")
    q.add_argument("--force", action="store_true", help="replace existing .npz files in --out")
    q.set_defaults(func=commands.cmd_rbf_train)
    q = rbf_sub.add_parser("benchmark", help="delta rule: per-sample loop vs vectorized vs closed form (JSON)")
    q.set_defaults(func=commands.cmd_rbf_benchmark)

    p = sub.add_parser("mi-sweep", help="the held robot driven at several MI values (thesis Figs 5.3-5.5)")
    p.add_argument("--preset", choices=("thesis", "corrected"), default="thesis")
    p.add_argument("--seconds", type=_number(0.02, MAX_SECONDS), default=10.0,
                   help="simulated seconds per MI (default 10)")
    p.add_argument("--mi", type=_number(0.0, 1.0, low_open=True), nargs="+", default=None,
                   help="MI values (default 0.05 .. 0.30 by 0.05)")
    p.add_argument("--seed", type=_number(0, 2**63 - 1, integer=True), default=0,
                   help="seed of the corrected preset's initial CPG phases")
    p.add_argument("--json", action="store_true", help="print a JSON list of {mi, leg, rmse_mm, period_s}")
    p.add_argument("--csv", default=None, help="also write the per-tick records to this CSV file")
    p.add_argument("--force", action="store_true", help="replace an existing --csv file")
    p.set_defaults(func=commands.cmd_mi_sweep)

    p = sub.add_parser("walk", help="walk online: CPG, premotor network, force feedback, dual-rate learner")
    p.add_argument("--preset", choices=PRESETS, default="thesis",
                   help="preset: a controller and the simulator it is meant for (selforg and emergent on "
                        "compliant joints, emergent on compliant feet)")
    p.add_argument("--alpha", default=None,
                   help="'adaptive', a fixed feedback strength, or 0 (for emergent: every load coupling off); "
                        "default: the preset's (adaptive for thesis and corrected)")
    p.add_argument("--seconds", type=_number(0.02, MAX_SECONDS), default=60.0, help="simulated seconds (default 60)")
    p.add_argument("--seed", type=_number(0, 2**63 - 1, integer=True), default=0,
                   help="seed of the force noise (and random initial phases)")
    p.add_argument("--masses", default="thesis", help="mass model: thesis (default) or insect")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON")
    p.add_argument("--csv", default=None, help="write the per-tick record to this CSV file")
    p.add_argument("--video", default=None, metavar="FILE",
                   help="write a video (.mp4 or .webm): the robot from its right side beside a live gait diagram")
    p.add_argument("--video-from", type=_number(0.0, MAX_SECONDS), default=0.0, metavar="S",
                   help="start the video at S seconds (default 0: the whole walk)")
    p.add_argument("--video-fps", type=_number(1.0, 100.0), default=20.0,
                   help="video frames per second, a divisor of the 100 Hz control rate: 1, 2, 4, 5, 10, 20 (default), "
                        "25, 50 or 100")
    p.add_argument("--force", action="store_true", help="replace an existing --csv or --video file")
    p.add_argument("--no-legacy-columns", action="store_true",
                   help="leave out the deprecated schema-1 column names (force_, o1_, o2_) of the --csv file")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=commands.cmd_walk)

    p = sub.add_parser("selforg", help="does a gait organize itself? many seeds from random initial phases")
    p.add_argument("--seeds", type=_number(1, 1000, integer=True), default=10,
                   help="number of seeds (runs seeds 1..N, N <= 1000; default 10)")
    p.add_argument("--alpha", default=None,
                   help="0 (uncoupled control; for emergent every load coupling off), a fixed value, or 'adaptive' "
                        "(default: the preset's fixed alpha)")
    p.add_argument("--preset", choices=PRESETS, default="selforg",
                   help="preset (default selforg; emergent: chapter 10's operating point on compliant feet); "
                        "its cells run on compliant joints unless --stiff")
    p.add_argument("--mechanism", choices=tuple(MECHANISMS), default=None,
                   help="a coordination mechanism of chapter 12 on the emergent preset's body (implies "
                        "--preset emergent)")
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE", dest="changes",
                   help="any ControllerParams change, dotted for a group's field, the value as JSON "
                        "(repeatable), e.g. --set coordination.rule=\"cruse\" --set gate.timeout_s=0.2")
    p.add_argument("--sim-set", action="append", default=[], metavar="FIELD=VALUE", dest="sim_changes",
                   help="any SimParams change, dotted for the joints' field, the value as JSON (repeatable, "
                        "after --soft-feet and --friction), e.g. --sim-set actuation.spring_nm_per_rad=80")
    p.add_argument("--neighbour", type=_number(0.0, 10.0), default=0.0,
                   help="Owaki-style neighbour-load gain (default 0: decoupled legs)")
    p.add_argument("--rule", choices=tuple(RULES), default=None,
                   help="feedback rule (default: neighbour with --neighbour > 0, else the preset's)")
    p.add_argument("--weights", default=None, metavar="A,P,C",
                   help="tegotae rule: weights of the leg in front, the leg behind and the contralateral leg "
                        "(default 0.7,0.1,0.2)")
    p.add_argument("--swing", type=_number(0.0, 10.0, low_open=True), default=None, metavar="S",
                   help="fixed swing time, s: the stance share then falls as --mi rises (default: stance share 0.70)")
    p.add_argument("--soft-feet", action="store_true",
                   help="compliant foot contacts (medaextra.control.presets.SOFT_FEET) "
                        "instead of rigid ones")
    p.add_argument("--friction", type=_number(0.0, 10.0, low_open=True), default=None,
                   help="foot friction coefficient (default 0.5)")
    p.add_argument("--terrain", choices=tuple(TERRAINS), default="plane",
                   help="the ground: level (default), a 5-degree slope uphill, or random blocks up to 1 cm")
    p.add_argument("--masses", default="thesis", help="mass model: thesis (default) or insect")
    p.add_argument("--knock", action="append", default=[], metavar="LEG@S",
                   help="knock this leg's CPG half a cycle at S seconds (repeatable); adds recovery")
    p.add_argument("--disable", action="append", default=[], metavar="LEG@S",
                   help="fold this leg up at S seconds, as after an amputation (repeatable)")
    p.add_argument("--mi", type=_number(0.0, 1.0, low_open=True), default=None, help="CPG MI (default: the preset's)")
    p.add_argument("--seconds", type=_number(5.0, MAX_SECONDS, low_open=True), default=40.0,
                   help="simulated seconds per seed (default 40)")
    p.add_argument("--stiff", action="store_true", help="stiff position servo instead of compliant joints")
    p.add_argument("--jobs", type=_number(1, 1024, integer=True), default=None,
                   help="parallel worker processes (default: $MEDAEXTRA_JOBS, else every available core; "
                        "capped at the available cores)")
    p.add_argument("--dask", default=None, metavar="ADDRESS",
                   help="run on a Dask cluster at ADDRESS ('local' starts one with --jobs workers; "
                        "default: $MEDAEXTRA_DASK, else worker processes)")
    p.add_argument("--no-cache", action="store_true",
                   help="do not read or write the result cache ($MEDAEXTRA_CACHE_DIR or .cache/book)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=commands.cmd_selforg)

    p = sub.add_parser("robot", help="the simulated robot: checks, URDF")
    rb_sub = p.add_subparsers(dest="robot_command", metavar="ACTION", required=True)
    q = rb_sub.add_parser("check", help="IK against pybullet, standing, static torques, replay error, speed")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.add_argument("--targets", type=_number(1, 100_000, integer=True), default=200,
                   help="random IK targets per leg (default 200)")
    q.add_argument("--ticks", type=_number(10, 1_000_000, integer=True), default=1000,
                   help="control ticks per benchmark repeat (default 1000)")
    q.set_defaults(func=commands.cmd_robot_check)
    q = rb_sub.add_parser("tick", help="benchmark: a walk's closed-loop tick against the physics inside it")
    q.add_argument("--preset", choices=PRESETS, default="emergent",
                   help="controller preset, on the simulator it is meant for (default emergent)")
    q.add_argument("--seconds", type=_number(1, 600), default=10.0, help="simulated seconds per repeat (default 10)")
    q.add_argument("--seed", type=_number(0, 2**31 - 1, integer=True), default=1, help="walk seed (default 1)")
    q.add_argument("--repeats", type=_number(1, 100, integer=True), default=3, help="repeats, best kept (default 3)")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(func=commands.cmd_robot_tick)
    q = rb_sub.add_parser("urdf", help="write the generated URDF")
    q.add_argument("--masses", default="thesis", help="mass model: thesis (default) or insect")
    q.add_argument("--out", default=None, help="file to write (default, or '-': stdout)")
    q.add_argument("--force", action="store_true", help="replace an existing --out file")
    q.set_defaults(func=commands.cmd_robot_urdf)

    p = sub.add_parser("notebooks", help="maintain the book's notebooks")
    nb_sub = p.add_subparsers(dest="notebooks_command", metavar="ACTION", required=True)
    q = nb_sub.add_parser("refresh", help="run notebooks in fast mode; keep only NBVAL_CHECK_OUTPUT outputs")
    q.add_argument("paths", nargs="+", help="notebook files")
    q.set_defaults(func=commands.cmd_notebooks_refresh)
    return parser


def _book_cache(args: argparse.Namespace) -> int:
    """``book-cache``: :func:`medaextra.bookcache.command`, imported when it runs (as the commands are)."""
    from medaextra.bookcache import command

    return command(args)


def _silence_stdout() -> None:
    """Point stdout at /dev/null so the interpreter's final flush does not report the closed pipe again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):  # stdout is not a real file (a test's capture): nothing to flush
        pass


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (2: bad input, 130: Ctrl-C, 143: SIGTERM)."""
    from medaextra.workers import Terminated, terminate_on_sigterm

    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        sys.stdout.flush()
    except BrokenPipeError:  # ``--help | head``
        _silence_stdout()
        return 141
    except SystemExit as exc:  # a bad option (usage and the error are printed) or --help / --version
        try:
            sys.stdout.flush()
        except BrokenPipeError:
            _silence_stdout()
        return int(exc.code or 0) if not isinstance(exc.code, str) else 2
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    prefix = f"medaextra {args.command}"
    try:
        with terminate_on_sigterm():
            code = int(args.func(args))
            sys.stdout.flush()  # a closed pipe shows here, not at exit
            return code
    except BrokenPipeError:  # the reader stopped (``| head``): stop quietly, as a SIGPIPE would
        _silence_stdout()
        return 141
    except Terminated:
        print(f"{prefix}: stopped by SIGTERM", file=sys.stderr)
        return 143
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted", file=sys.stderr)
        return 130
    except (ValueError, FileNotFoundError) as exc:
        print(f"{prefix}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # permissions, full disk, ...: name the file
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"{prefix}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except RuntimeError as exc:  # a simulation that left the valid state (SimulationFailure)
        print(f"{prefix}: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
