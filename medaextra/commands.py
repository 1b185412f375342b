"""The command line's subcommands: one function per command, taking the parsed arguments and
returning an exit code (:mod:`medaextra.cli` builds the parser and runs them).

Each imports what it needs when it runs, so that ``medaextra --help`` starts without loading the
simulator.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from medaextra.paths import check_distinct, check_named, check_output
from medaextra.validation import parse_change, parse_leg_at, parse_weights


def _dump(data) -> str:
    """Strict JSON (NaN and infinity become null)."""
    from medaextra.cache import json_ready

    return json.dumps(json_ready(data), indent=2, allow_nan=False)


def _output(path: str | None, force: bool, flag: str = "--out"):
    """Check an output file before the work starts (None passes; an empty path is an error naming ``flag``)."""
    return None if path is None else check_output(check_named(path, flag), overwrite=force)


def cmd_morphology(args: argparse.Namespace) -> int:
    from medaextra.body.insect import sum_check
    from medaextra.body.masses import MASS_MODELS
    from medaextra.body.robot import RobotGeometry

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
        print(_dump(result))
    else:
        print(f"MedaExtra: {geo.scale:g}x insect, body length {geo.body_length_m:.4f} m")
        for name, m in result["mass_models"].items():
            print(f"  mass model {name:7s} {m['total_kg']:.4f} kg (feet {m['feet_fraction']:.0%})")
        print(geo.table().to_string(float_format=lambda v: f"{v:.4f}"))
    return 0


def cmd_env(args: argparse.Namespace) -> int:
    from medaextra.notebook import environment_report

    report = environment_report()
    print(_dump(report["value"].to_dict()) if args.json else report.to_string())
    return 0


def cmd_fingerprint(args: argparse.Namespace) -> int:
    from medaextra.cache import closure_fingerprint, code_fingerprint, fingerprint_inputs

    if args.files:
        print("\n".join(str(path) for path in sorted(fingerprint_inputs(modules=args.module))))
    print(code_fingerprint() if args.module is None else closure_fingerprint(args.module))
    return 0


def cmd_notebooks_refresh(args: argparse.Namespace) -> int:
    from medaextra.notebook import refresh_reference_outputs

    for name in args.paths:
        path = Path(name)
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no such notebook")
        n = refresh_reference_outputs(path)
        print(f"{path}: {n} reference cell(s) refreshed, all other outputs stripped")
    return 0


def cmd_traces_summary(args: argparse.Namespace) -> int:
    import warnings

    from medaextra.data.footloops import analyse_recording, summary

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            rows = summary(analyse_recording(args.dir))
        finally:  # the warnings matter most when the analysis then fails
            for w in caught:
                print(f"warning: {w.message}", file=sys.stderr)
    if args.json:
        print(_dump(rows))
    else:
        print(f"source: {rows[0]['source']}")
        for r in rows:
            print(f"{r['leg']}: stride {r['stride_mm']:.1f} mm, lift {r['lift_mm']:.1f} mm, lateral "
                  f"{r['lateral_excursion_mm']:.1f} mm, swing {r['swing_s']:.2f} s, duty {r['duty_factor']:.3f}")
    return 0


def cmd_traces_synthesize(args: argparse.Namespace) -> int:
    from medaextra.data import synthetic

    seed = synthetic.DEFAULT_SEED if args.seed is None else args.seed
    check_named(args.out, "--out")
    if args.out is None:
        if not args.force:
            differ = synthetic.shipped_differences(seed)
            if differ:
                raise ValueError(f"--seed {seed} would replace the shipped stand-in ({', '.join(differ)}) and its "
                                 "manifest rows with other content: give --out DIR, or --force to replace them")
        for r in synthetic.regenerate_shipped(seed):
            print(f"{r['sha256']}  {r['file']}")
        print("data/MANIFEST.csv updated")
    else:
        for name, digest in synthetic.write_synthetic_set(args.out, seed, overwrite=args.force).items():
            print(f"{digest}  {args.out}/{name}")
    return 0


def cmd_cpg_period(args: argparse.Namespace) -> int:
    from medaextra.control.cpg import period

    steps = period(args.mi)
    if args.json:
        print(json.dumps({"mi": args.mi, "period_steps": round(steps, 4)}, allow_nan=False))
    else:
        print(f"{steps:.2f}")
    return 0


def cmd_robot_check(args: argparse.Namespace) -> int:
    from medaextra.experiments.checks import robot_check

    result = robot_check(n_targets=args.targets, bench_ticks=args.ticks)
    if args.json:
        print(_dump(result))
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


def cmd_robot_tick(args: argparse.Namespace) -> int:
    from medaextra.experiments.benchmarks import describe_tick, tick_benchmark

    result = tick_benchmark(preset=args.preset, seconds=args.seconds, seed=args.seed, repeats=args.repeats)
    print(_dump(result) if args.json else describe_tick(result, args.repeats))
    return 0


def cmd_robot_urdf(args: argparse.Namespace) -> int:
    from medaextra.body.urdf import urdf_text
    from medaextra.paths import atomic_target

    to_stdout = args.out in (None, "-")
    _output(None if to_stdout else args.out, args.force)
    text = urdf_text(masses=args.masses)
    if to_stdout:
        sys.stdout.write(text)
        return 0
    with atomic_target(args.out, overwrite=args.force) as tmp:
        tmp.write_text(text)
    print(f"{Path(args.out)}: MedaExtra URDF ({args.masses} masses)")
    return 0


def cmd_rbf_train(args: argparse.Namespace) -> int:
    from medaextra.control import networks, premotor
    from medaextra.data.footloops import analyse_recording

    presets = list(networks.DERIVED) if args.preset == "both" else [args.preset]
    if args.write:
        if args.out is not None:
            raise ValueError("--write regenerates data/derived; use --out DIR to write elsewhere, not both")
    check_named(args.out, "--out")
    if args.out is not None:
        if not Path(args.out).is_dir():
            raise ValueError(f"--out {args.out}: no such directory")
        for preset in presets:
            _output(str(Path(args.out) / networks.DERIVED[preset]), args.force)
    if args.write:
        from medaextra.experiments.artifacts import regenerate_shipped

        for row in regenerate_shipped():
            print(f"{row['sha256']}  {row['file']}", file=sys.stderr)
    rec = analyse_recording()
    result = {}
    for preset in presets:
        tr = networks.preset_training(preset, rec)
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
            net = tr.delta if preset == "thesis" else tr.closed
            path = premotor.save(net, Path(args.out) / networks.DERIVED[preset], overwrite=args.force)
            print(f"wrote {path}", file=sys.stderr)
    if args.json:
        print(_dump(result))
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


def cmd_rbf_benchmark(args: argparse.Namespace) -> int:
    from medaextra.body.trajectories import thesis_trajectories
    from medaextra.data.footloops import analyse_recording
    from medaextra.experiments.benchmarks import training_benchmark

    traj, _ = thesis_trajectories(analyse_recording().thesis_loops)
    res = training_benchmark(traj)
    print(_dump({k: float(f"{v:.4g}") for k, v in res.items()}))
    return 0


def cmd_mi_sweep(args: argparse.Namespace) -> int:
    from medaextra.experiments.mi_sweep import THESIS_MI_VALUES, SweepParams, mi_sweep

    mis = tuple(args.mi) if args.mi else THESIS_MI_VALUES
    params = SweepParams(preset=args.preset, mi_values=mis, seconds=args.seconds,
                         settle_s=min(2.0, args.seconds / 2))
    _output(args.csv, args.force, "--csv")
    sweep = mi_sweep(params, seed=args.seed)
    if args.csv:
        sweep.to_csv(args.csv, overwrite=args.force)
        print(f"wrote {args.csv} ({len(sweep.runs)} MI values)", file=sys.stderr)
    rows = sweep.summary()
    if args.json:
        print(_dump(rows))
    else:
        print(f"preset {args.preset}: {args.seconds:g} s per MI, wall {sweep.wall_s:.1f} s")
        for r in rows:
            print(f"  MI {r['mi']:.2f}  {r['leg']}  tracking RMSE {r['rmse_mm']:6.1f} mm  "
                  f"(commanded {r['command_rmse_mm']:5.1f} mm)  period {r['period_s']:.3f} s")
    return 0


def _parse_alpha(text: str):
    from medaextra.control.controller import ADAPTIVE

    if text == ADAPTIVE:
        return ADAPTIVE
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"--alpha = {text!r} is invalid: must be 'adaptive' or a number in [0, 10]") from None
    if not 0 <= value <= 10:  # NaN fails too
        raise ValueError(f"--alpha = {text!r} is invalid: must be 'adaptive' or a number in [0, 10]")
    return value


def _preset_alpha(text: str | None):
    """``--alpha``: ``adaptive`` (ADAPTIVE), a number, or, when not given, None: the preset's own alpha
    (left to the preset, so that a preset whose own alpha is 0 is not taken for its control)."""
    return None if text is None else _parse_alpha(text)


def cmd_walk(args: argparse.Namespace) -> int:
    from medaextra.control.presets import preset
    from medaextra.experiments.walk import sim_for, summary, walk
    from medaextra.sim.trace import OUTPUT_SCHEMA_VERSION

    params = preset(args.preset, alpha=_preset_alpha(args.alpha))  # ADAPTIVE: the preset's rule adapts it
    args.alpha = params.alpha if isinstance(params.alpha, str) else f"{params.alpha:g}"
    sim = sim_for(args.preset, mi=params.mi, masses=args.masses)
    check_distinct({"--csv": args.csv, "--video": check_named(args.video, "--video")})
    _output(args.csv, args.force, "--csv")
    label = f"walk {args.preset} alpha={args.alpha}"
    if args.video is not None:
        from medaextra.plots.video import CODECS, record as record_video
        from medaextra.sim.render import frame_rates

        rates = frame_rates(sim.control_dt_s)
        for bad, flag, value, need in ((Path(args.video).suffix.lower() not in CODECS, "--video", args.video,
                                        f"end in {' or '.join(CODECS)}"), (args.video_from >= args.seconds, "--video-from",
                                        args.video_from, f"be before the end ({args.seconds:g} s)"),
                                       (args.video_fps not in rates, "--video-fps", args.video_fps, f"divide the "
                                        f"{1 / sim.control_dt_s:g} Hz control rate: one of {', '.join(map('{:g}'.format, rates))}")):
            if bad:
                raise ValueError(f"{flag} = {value!r} is invalid: must {need}")
        _output(args.video, args.force, "--video")
        record, _ = record_video(params, args.video, seconds=args.seconds, seed=args.seed, sim=sim, label=label,
                                 windows=((args.video_from, args.seconds),), fps=args.video_fps, overwrite=args.force,
                                 title=f"{args.preset}, seed {args.seed}", progress=not args.quiet)
        print(f"wrote {args.video}", file=sys.stderr)
    else:
        record = walk(params, seconds=args.seconds, seed=args.seed, sim=sim, progress=not args.quiet, label=label)
    if args.csv is not None:
        record.to_csv(args.csv, overwrite=args.force, legacy_columns=not args.no_legacy_columns)
        print(f"wrote {args.csv} ({len(record.t)} ticks)", file=sys.stderr)
    m = summary(record)
    keys = ("distance_m", "forward_speed_m_s", "speed_bl_s", "heading_change_deg", "fell", "alpha_final")
    out = {"schema_version": OUTPUT_SCHEMA_VERSION, **{k: m[k] for k in keys}}
    out.update({k: m[k] for k in m if k not in keys})
    if record.failure:
        out["failure"] = record.failure
    if args.json:
        print(_dump(out))
    else:
        print(f"{args.preset}, alpha {args.alpha}, {m['duration_s']:.1f} s: {m['distance_m']:.2f} m, "
              f"{m['forward_speed_m_s']:.3f} m/s ({m['speed_bl_s']:.2f} BL/s), heading {m['heading_change_deg']:+.0f} deg, "
              f"fell: {m['fell']}; final alpha " + " ".join(f"{a:.3f}" for a in m["alpha_final"]))
    return 0


def cmd_selforg(args: argparse.Namespace) -> int:
    from medaextra.cache import ResultCache
    from medaextra.control.presets import MECHANISMS, SOFT_FEET, preset
    from medaextra.experiments import selforg
    from medaextra.settings import dask_scheduler, default_cache_dir
    from medaextra.workers import capped_jobs

    perturbation = tuple((kind, *parse_leg_at(flag, value)) for kind, flag, values in
                         (("knock", "--knock", args.knock), ("disable", "--disable", args.disable))
                         for value in values)
    overrides = ()  # a mechanism's changes first: the flags below change it further
    if args.mechanism is not None:
        if args.preset not in ("selforg", "emergent"):  # selforg: the flag's default, not asked for
            raise ValueError(f"--preset = {args.preset!r} is invalid with --mechanism (it runs on the emergent preset)")
        args.preset, overrides = "emergent", MECHANISMS[args.mechanism][1]
    rule = args.rule or ("neighbour" if args.neighbour else None)
    overrides += (("feedback.rule", rule),) if rule else ()
    if args.neighbour:
        overrides += (("feedback.neighbour_gain", args.neighbour),)
    rule = rule or preset(args.preset).feedback.rule
    if args.weights is not None:
        if rule != "tegotae":
            raise ValueError(f"--weights = {args.weights!r} is invalid: it needs --rule tegotae")
        overrides += tuple(zip(("feedback.anterior_weight", "feedback.posterior_weight",
                                "feedback.contralateral_weight"), parse_weights(args.weights)))
    if args.rule == "local" and args.neighbour:
        raise ValueError(f"--neighbour = {args.neighbour:g} is invalid with --rule local (it has no neighbour term)")
    if args.rule in ("neighbour", "tegotae") and not args.neighbour and not preset(args.preset).feedback.neighbour_gain:
        raise ValueError(f"--rule {args.rule} needs --neighbour G > 0 (preset {args.preset} has no neighbour gain)")
    if args.swing is not None:
        overrides += (("swing_s", args.swing),)
    overrides += tuple(parse_change(text) for text in args.changes)
    sim = (SOFT_FEET if args.soft_feet else ()) + (() if args.friction is None else (("foot_friction", args.friction),))
    sim += tuple(parse_change(text, "--sim-set", "actuation.spring_nm_per_rad=80") for text in args.sim_changes)
    params = selforg.Cell(preset=args.preset, alpha=_preset_alpha(args.alpha), mi=args.mi,
                          seconds=args.seconds, compliant=not args.stiff, perturbation=perturbation,
                          overrides=overrides, sim_overrides=sim, terrain=args.terrain, masses=args.masses)
    jobs, note = capped_jobs(args.jobs)  # None: $MEDAEXTRA_JOBS (a bad value is an error now) or the cores
    if note and args.dask is None and dask_scheduler() is None:  # no note for a Dask cluster
        print(f"note: {note}", file=sys.stderr)
    cache = None if args.no_cache else default_cache_dir()
    if cache is not None:  # a cache path that is a file is an error now, not after the runs
        ResultCache(cache)
    result = selforg.run_seeds(params, range(1, args.seeds + 1), jobs=jobs, scheduler=args.dask, cache_dir=cache)
    from medaextra.sim.trace import OUTPUT_SCHEMA_VERSION

    cp = params.controller_params()
    out = {"schema_version": OUTPUT_SCHEMA_VERSION, "preset": params.preset, "mechanism": args.mechanism,
           "rule": cp.feedback.rule, "coordination": cp.coordination.rule, **result.to_json()}
    if args.json:
        print(_dump(out))
    else:
        for s in out["seeds"]:
            print(f"seed {s['seed']:3d}: commanded locked {str(s['locked']):5s} {s['gait_class']:12s} "
                  f"| footfalls locked {str(s['contact_locked']):5s} {s['contact_class']:12s} "
                  f"| {_fmt(s['speed_bl_s'], '.2f')} BL/s, fell {s['fell']}")
        print(f"commanded events: fraction locked {out['fraction_locked']:.2f}, majority {out['majority_class']} "
              f"({out['majority_fraction']:.2f}); measured footfalls: fraction locked "
              f"{out['contact_fraction_locked']:.2f}, majority {out['contact_majority_class']} "
              f"({out['contact_majority_fraction']:.2f})")
        if out["clean_share"] is not None:
            print("clean steps (one swing per cycle) per leg: " + " ".join(f"{v:.2f}" for v in out["clean_share"]))
    return 0


def _fmt(value, spec: str) -> str:
    return "-" if value is None else format(value, spec)
