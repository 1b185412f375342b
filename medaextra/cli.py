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


def _cmd_traces_summary(args: argparse.Namespace) -> int:
    import warnings

    from medaextra.footloops import analyse_recording, summary

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rows = summary(analyse_recording(args.dir))
    for w in caught:
        print(f"warning: {w.message}", file=sys.stderr)
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        print(f"source: {rows[0]['source']}")
        for r in rows:
            print(f"{r['leg']}: stride {r['stride_mm']:.1f} mm, lift {r['lift_mm']:.1f} mm, lateral "
                  f"{r['lateral_excursion_mm']:.1f} mm, swing {r['swing_s']:.2f} s, duty {r['duty_factor']:.3f}")
    return 0


def _cmd_traces_synthesize(args: argparse.Namespace) -> int:
    from medaextra import synthetic

    seed = synthetic.DEFAULT_SEED if args.seed is None else args.seed
    if args.out is None:
        for r in synthetic.regenerate_shipped(seed):
            print(f"{r['sha256']}  {r['file']}")
        print("data/MANIFEST.csv updated")
    else:
        for name, digest in synthetic.write_synthetic_set(args.out, seed).items():
            print(f"{digest}  {args.out}/{name}")
    return 0


def _cmd_cpg_period(args: argparse.Namespace) -> int:
    from medaextra.cpg import period

    steps = period(args.mi)
    if args.json:
        print(json.dumps({"mi": args.mi, "period_steps": round(steps, 4)}))
    else:
        print(f"{steps:.2f}")
    return 0


def _cmd_robot_check(args: argparse.Namespace) -> int:
    from medaextra.diagnostics import robot_check

    result = robot_check(n_targets=args.targets, bench_ticks=args.ticks)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"IK -> pybullet FK max error: {result['ik_fk_max_error_m']:.3g} m over {args.targets} targets per leg")
        print(f"standing height ({result['mass_model']} masses): {result['standing_height_m']:.4f} m")
        for name, tau in result["static_torque_nm"].items():
            print(f"static torque, {name} masses: {tau:.3f} N m (limit {result['torque_limit_nm']:g})")
        err = ", ".join(f"{k} {v:.1f}" for k, v in result["replay_foot_error_mm"].items())
        print(f"replay at {result['replay_period_s']} s per cycle, foot RMSE mm: {err}")
        print(f"closed loop {result['steps_per_s_closed_loop']:.0f} steps/s, bare {result['steps_per_s_bare']:.0f} "
              f"steps/s, ratio {result['ratio']:.2f}, {result['real_time_factor_closed_loop']:.1f}x real time")
    return 0


def _cmd_robot_urdf(args: argparse.Namespace) -> int:
    from pathlib import Path

    from medaextra.files import atomic_target
    from medaextra.urdf import urdf_text

    text = urdf_text(masses=args.masses)
    if args.out is None:
        sys.stdout.write(text)
        return 0
    with atomic_target(args.out) as tmp:
        tmp.write_text(text)
    out = Path(args.out)
    print(f"{out}: MedaExtra URDF ({args.masses} masses)")
    return 0


def _cmd_rbf_train(args: argparse.Namespace) -> int:
    from medaextra import premotor
    from medaextra.footloops import analyse_recording

    if args.write:
        if args.out is not None:
            raise ValueError("--write regenerates data/derived; use --out DIR to write elsewhere, not both")
        for row in premotor.regenerate_shipped():
            print(f"{row['sha256']}  {row['file']}", file=sys.stderr)
    rec = analyse_recording()
    presets = list(premotor.DERIVED) if args.preset == "both" else [args.preset]
    result = {}
    for preset in presets:
        tr = premotor.preset_training(preset, rec)
        s = tr.summary()
        scan = premotor.window_sweep(tr.targets) if preset == "thesis" else None
        if scan is not None:
            s["window_scan"] = {"best_window": int(scan.score().argmin()), "best_score": float(scan.score().min()),
                                "thesis_window": tr.window, "thesis_window_score": float(scan.score()[tr.window]),
                                "best_window_joints_only": int(scan.score("joints").argmin()),
                                "wall_s": scan.wall_s}
        s["source"] = rec.source
        result[preset] = s
        if args.out is not None:
            from pathlib import Path

            net = tr.delta if preset == "thesis" else tr.closed
            print(f"wrote {premotor.save(net, Path(args.out) / premotor.DERIVED[preset])}", file=sys.stderr)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for preset, s in result.items():
            print(f"{preset}: centres {s['centers']}, window {s['window']}, MI {s['mi']}, {s['wall_s']:.2f} s")
            for leg, outs in s["legs"].items():
                cells = "  ".join(f"{o} {v['rmse_delta']:.4f}/{v['rmse_closed']:.4f} ({v['epochs']} ep)"
                                  for o, v in outs.items())
                print(f"  {leg}: {cells}")
            if "window_scan" in s:
                w = s["window_scan"]
                print(f"  window scan: best {w['best_window']} ({w['best_score']:.3f}) vs the thesis's "
                      f"{w['thesis_window']} ({w['thesis_window_score']:.3f}); {w['wall_s']:.2f} s")
    return 0


def _cmd_rbf_benchmark(args: argparse.Namespace) -> int:
    from medaextra import premotor
    from medaextra.footloops import analyse_recording
    from medaextra.trajectories import thesis_trajectories

    traj, _ = thesis_trajectories(analyse_recording().thesis_loops)
    res = premotor.benchmark(traj)
    print(json.dumps({k: float(f"{v:.4g}") for k, v in res.items()}, indent=2))
    return 0


def _cmd_mi_sweep(args: argparse.Namespace) -> int:
    from medaextra.experiments import THESIS_MI_VALUES, SweepParams, mi_sweep

    mis = tuple(args.mi) if args.mi else THESIS_MI_VALUES
    params = SweepParams(preset=args.preset, mi_values=mis, seconds=args.seconds,
                         settle_s=min(2.0, args.seconds / 2))
    sweep = mi_sweep(params, seed=args.seed)
    if args.csv:
        sweep.to_csv(args.csv)
        print(f"wrote {args.csv} ({len(sweep.runs)} MI values)", file=sys.stderr)
    rows = sweep.summary()
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        print(f"preset {args.preset}: {args.seconds:g} s per MI, wall {sweep.wall_s:.1f} s")
        for r in rows:
            print(f"  MI {r['mi']:.2f}  {r['leg']}  tracking RMSE {r['rmse_mm']:6.1f} mm  "
                  f"(commanded {r['command_rmse_mm']:5.1f} mm)  period {r['period_s']:.3f} s")
    return 0


def _parse_alpha(text: str):
    if text == "adaptive":
        return None
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"--alpha = {text!r} is invalid: must be 'adaptive' or a number >= 0") from None
    if not value >= 0:
        raise ValueError(f"--alpha = {text!r} is invalid: must be 'adaptive' or a number >= 0")
    return value


def _cmd_walk(args: argparse.Namespace) -> int:
    from medaextra.controller import preset
    from medaextra.experiments import walk
    from medaextra.sim import SimParams

    params = preset(args.preset, alpha=_parse_alpha(args.alpha))
    record = walk(params, seconds=args.seconds, seed=args.seed, sim=SimParams(masses=args.masses),
                  progress=not args.quiet, label=f"walk {args.preset} alpha={args.alpha}")
    if args.csv:
        record.to_csv(args.csv)
        print(f"wrote {args.csv} ({len(record.t)} ticks)", file=sys.stderr)
    m = record.metrics()
    keys = ("distance_m", "forward_speed_m_s", "speed_bl_s", "heading_change_deg", "fell", "alpha_final")
    out = {k: m[k] for k in keys}
    out.update({k: m[k] for k in m if k not in keys})
    if record.failure:
        out["failure"] = record.failure
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(f"{args.preset}, alpha {args.alpha}, {m['duration_s']:.1f} s: {m['distance_m']:.2f} m, "
              f"{m['forward_speed_m_s']:.3f} m/s ({m['speed_bl_s']:.2f} BL/s), heading {m['heading_change_deg']:+.0f} deg, "
              f"fell: {m['fell']}; final alpha " + " ".join(f"{a:.3f}" for a in m["alpha_final"]))
    return 0


def _cmd_selforg(args: argparse.Namespace) -> int:
    from medaextra import selforg

    if args.seeds < 1:
        raise ValueError(f"--seeds = {args.seeds} is invalid: must be >= 1")
    perturbation = tuple((kind, *_parse_leg_at(flag, value)) for kind, flag, values in
                         (("knock", "--knock", args.knock), ("disable", "--disable", args.disable))
                         for value in values)
    overrides = (("neighbour_gain", args.neighbour),) if args.neighbour else ()
    params = selforg.SelforgParams(preset=args.preset, alpha=_parse_alpha(args.alpha), mi=args.mi,
                                   seconds=args.seconds, events=args.events, compliant=not args.stiff,
                                   perturbation=perturbation, overrides=overrides)
    cache = None if args.no_cache else selforg.default_cache_dir()
    result = selforg.run_seeds(params, range(1, args.seeds + 1), jobs=args.jobs, scheduler=args.dask,
                               cache_dir=cache)
    out = result.to_json()
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        for s in out["seeds"]:
            print(f"seed {s['seed']:3d}: locked {str(s['locked']):5s} {s['gait_class']:12s} "
                  f"convergence {s['convergence_cycles']} cycles, {s['speed_bl_s']:.2f} BL/s, fell {s['fell']}")
        print(f"fraction locked {out['fraction_locked']:.2f}, majority {out['majority_class']} "
              f"({out['majority_fraction']:.2f})")
    return 0


def _parse_leg_at(flag: str, value: str) -> tuple[str, float]:
    """``LEG@SECONDS`` (e.g. ``LF@30``) -> ("LF", 30.0); a clear error otherwise."""
    leg, sep, at = value.partition("@")
    try:
        return leg, float(at)
    except ValueError:
        raise ValueError(f"{flag} = {value!r} is invalid: must be LEG@SECONDS, e.g. LF@30") from None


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

    p = sub.add_parser("traces", help="Kiel foot traces: summary of a recording, synthetic stand-in")
    tr_sub = p.add_subparsers(dest="traces_command", metavar="ACTION", required=True)
    q = tr_sub.add_parser("summary", help="per right leg: stride, lift, lateral excursion, swing, duty factor")
    q.add_argument("dir", nargs="?", default=None,
                   help="folder of Tracker1..6.txt (default: $MEDAEXTRA_KIEL_DIR or the synthetic stand-in)")
    q.add_argument("--json", action="store_true", help="print a JSON list, one object per right leg")
    q.set_defaults(func=_cmd_traces_summary)
    q = tr_sub.add_parser("synthesize", help="regenerate the synthetic stand-in bit-identically")
    q.add_argument("--out", default=None, help="write here instead of data/kiel/synthetic (manifest untouched)")
    q.add_argument("--seed", type=int, default=None, help="generator seed (default: the shipped one)")
    q.set_defaults(func=_cmd_traces_synthesize)

    p = sub.add_parser("cpg", help="the SO(2) central pattern generator")
    cpg_sub = p.add_subparsers(dest="cpg_command", metavar="ACTION", required=True)
    q = cpg_sub.add_parser("period", help="period of the free-running limit cycle, in control steps")
    q.add_argument("--mi", type=float, default=0.1, help="modulatory input MI (default 0.1)")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.set_defaults(func=_cmd_cpg_period)

    p = sub.add_parser("rbf", help="the RBF premotor networks: training, benchmark")
    rbf_sub = p.add_subparsers(dest="rbf_command", metavar="ACTION", required=True)
    q = rbf_sub.add_parser("train", help="train the presets' networks; RMSE of delta rule and closed form")
    q.add_argument("--preset", choices=("thesis", "corrected", "both"), default="both")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.add_argument("--write", action="store_true",
                   help="regenerate data/derived/rbf_*.npz from the synthetic stand-in (updates the manifest)")
    q.add_argument("--out", default=None, help="also save the trained networks (.npz) into this folder")
    q.set_defaults(func=_cmd_rbf_train)
    q = rbf_sub.add_parser("benchmark", help="delta rule: per-sample loop vs vectorized vs closed form (JSON)")
    q.set_defaults(func=_cmd_rbf_benchmark)

    p = sub.add_parser("mi-sweep", help="the held robot driven at several MI values (thesis Figs 5.3-5.5)")
    p.add_argument("--preset", choices=("thesis", "corrected"), default="thesis")
    p.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per MI (default 10)")
    p.add_argument("--mi", type=float, nargs="+", default=None, help="MI values (default 0.05 .. 0.30 by 0.05)")
    p.add_argument("--seed", type=int, default=0, help="seed of the corrected preset's initial CPG phases")
    p.add_argument("--json", action="store_true", help="print a JSON list of {mi, leg, rmse_mm, period_s}")
    p.add_argument("--csv", default=None, help="also write the per-tick records to this CSV file")
    p.set_defaults(func=_cmd_mi_sweep)

    p = sub.add_parser("walk", help="walk online: CPG, premotor network, force feedback, dual-rate learner")
    p.add_argument("--preset", choices=("thesis", "corrected"), default="thesis")
    p.add_argument("--alpha", default="adaptive", help="'adaptive' (default) or a fixed feedback strength")
    p.add_argument("--seconds", type=float, default=60.0, help="simulated seconds (default 60)")
    p.add_argument("--seed", type=int, default=0, help="seed of the force noise (and random initial phases)")
    p.add_argument("--masses", default="thesis", help="mass model: thesis (default) or insect")
    p.add_argument("--json", action="store_true", help="print the metrics as JSON")
    p.add_argument("--csv", default=None, help="write the per-tick record to this CSV file")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_walk)

    p = sub.add_parser("selforg", help="does a gait organize itself? many seeds from random initial phases")
    p.add_argument("--seeds", type=int, default=10, help="number of seeds (1..N, default 10)")
    p.add_argument("--alpha", default="0.03", help="0 (uncoupled control), a fixed value, or 'adaptive'")
    p.add_argument("--preset", choices=("selforg", "corrected"), default="selforg")
    p.add_argument("--neighbour", type=float, default=0.0,
                   help="Owaki-style neighbour-load gain (default 0: decoupled legs)")
    p.add_argument("--knock", action="append", default=[], metavar="LEG@S",
                   help="knock this leg's CPG half a cycle at S seconds (repeatable); adds recovery")
    p.add_argument("--disable", action="append", default=[], metavar="LEG@S",
                   help="fold this leg up at S seconds, as after an amputation (repeatable)")
    p.add_argument("--mi", type=float, default=None, help="CPG MI (default: the preset's)")
    p.add_argument("--seconds", type=float, default=40.0, help="simulated seconds per seed (default 40)")
    p.add_argument("--events", choices=("commanded", "contact"), default="commanded",
                   help="lift-offs from the commanded stance (default) or from measured contact")
    p.add_argument("--stiff", action="store_true", help="stiff position servo instead of compliant joints")
    p.add_argument("--jobs", type=int, default=1, help="parallel worker processes (joblib)")
    p.add_argument("--dask", default=None, metavar="ADDRESS",
                   help="run on a Dask cluster through joblib's Dask backend ('local' starts one)")
    p.add_argument("--no-cache", action="store_true", help="do not read or write .cache/selforg")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=_cmd_selforg)

    p = sub.add_parser("robot", help="the simulated robot: checks, URDF")
    rb_sub = p.add_subparsers(dest="robot_command", metavar="ACTION", required=True)
    q = rb_sub.add_parser("check", help="IK against pybullet, standing, static torques, replay error, speed")
    q.add_argument("--json", action="store_true", help="print JSON")
    q.add_argument("--targets", type=int, default=200, help="random IK targets per leg (default 200)")
    q.add_argument("--ticks", type=int, default=1000, help="control ticks per benchmark repeat (default 1000)")
    q.set_defaults(func=_cmd_robot_check)
    q = rb_sub.add_parser("urdf", help="write the generated URDF")
    q.add_argument("--masses", default="thesis", help="mass model: thesis (default) or insect")
    q.add_argument("--out", default=None, help="file to write (default: stdout)")
    q.set_defaults(func=_cmd_robot_urdf)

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
