"""Command-line interface: ``medaextra`` / ``python -m medaextra``.

Each subcommand is a small function that takes the parsed arguments and returns an exit code;
later chapters add theirs to :func:`build_parser`. Errors in user input print one line to
stderr and exit with status 2.
"""

from __future__ import annotations

import argparse
import json
import sys

from medaextra import __version__


def _cmd_morphology(args: argparse.Namespace) -> int:
    from medaextra.morphology import MASS_MODELS, RobotGeometry, sum_check

    geo = RobotGeometry()
    result = {
        "body_length_m": round(geo.body_length_m, 6),
        "scale": geo.scale,
        "legs": {leg: {k: round(float(v), 6) for k, v in row.items()}
                 for leg, row in geo.table().iterrows()},
        "mass_models": {name: {"total_kg": round(m.total_kg, 6), "feet_fraction": round(m.feet_fraction, 4)}
                        for name, m in MASS_MODELS.items()},
        "sums_within_sd": {f"{q}/{w}": bool(v) for (q, w), v in sum_check()["within_sd"].items()},
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"MedaExtra: {geo.scale:g}x insect, body length {geo.body_length_m:.4f} m")
        for name, m in result["mass_models"].items():
            print(f"  mass model {name:7s} {m['total_kg']:.4f} kg (feet {m['feet_fraction']:.0%})")
        print(geo.table().to_string(float_format=lambda v: f"{v:.4f}"))
    return 0


def _cmd_env(args: argparse.Namespace) -> int:
    from medaextra.notebook import environment_report

    report = environment_report()
    if args.json:
        print(json.dumps(report["value"].to_dict(), indent=2))
    else:
        print(report.to_string())
    return 0


def _cmd_notebooks_refresh(args: argparse.Namespace) -> int:
    from pathlib import Path

    from medaextra.notebook import refresh_reference_outputs

    for name in args.paths:
        path = Path(name)
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no such notebook")
        n = refresh_reference_outputs(path)
        print(f"{path}: {n} reference cell(s) refreshed, all other outputs stripped")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog="medaextra",
        description="The MedaExtra stick-insect robot thesis, reproducible: data, robot, controller, experiments.",
    )
    parser.add_argument("--version", action="version", version=f"medaextra {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("morphology", help="robot geometry (5x insect) and mass models")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_morphology)

    p = sub.add_parser("env", help="package versions and git commit")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_env)

    p = sub.add_parser("notebooks", help="maintain the book's notebooks")
    nb_sub = p.add_subparsers(dest="notebooks_command", metavar="ACTION", required=True)
    q = nb_sub.add_parser("refresh", help="run notebooks in fast mode; keep only NBVAL_CHECK_OUTPUT outputs")
    q.add_argument("paths", nargs="+", help="notebook files")
    q.set_defaults(func=_cmd_notebooks_refresh)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        return int(args.func(args))
    except (ValueError, FileNotFoundError) as exc:
        print(f"medaextra {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
