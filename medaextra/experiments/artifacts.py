"""The shipped derived files (the presets' trained networks in ``data/derived``) and how they are
regenerated: bit for bit on one machine, within :data:`~medaextra.control.networks.WEIGHT_TOLERANCE` of
the largest weight on another CPU (BLAS rounds otherwise there).
"""

from __future__ import annotations

from pathlib import Path

from medaextra.control.networks import DERIVED, preset_training
from medaextra.control.premotor import save
from medaextra.data.footloops import analyse_recording
from medaextra.data.manifest import sha256, update_manifest
from medaextra.paths import DATA_DIR, SYNTHETIC_DIR


def regenerate_shipped(out_dir: Path | None = None) -> list[dict[str, str]]:
    """Retrain the default networks on the shipped synthetic recording and rewrite them; update the
    manifest when writing to ``data/derived``. (Train on other recordings with :func:`preset_training`
    and :func:`save`, or ``medaextra rbf train --out DIR`` with ``MEDAEXTRA_KIEL_DIR`` set.)"""
    target = Path(out_dir) if out_dir is not None else DATA_DIR / "derived"
    target.mkdir(parents=True, exist_ok=True)
    rec = analyse_recording(SYNTHETIC_DIR)  # the shipped files always derive from the shipped stand-in
    rows = []
    for preset, name in DERIVED.items():
        tr = preset_training(preset, rec)
        net = tr.delta if preset == "thesis" else tr.closed
        path = save(net, target / name)
        rows.append({"file": f"data/derived/{name}",
                     "origin": f"medaextra.control.networks.preset_training('{preset}') on {rec.source}",
                     "units": "centers: CPG outputs (o1, o2); weights: rad per kernel (TC, CTr, FTi), label (contact)",
                     "sha256": sha256(path), "regenerate": "python -m medaextra rbf train --write"})
    if out_dir is None:
        update_manifest(rows)
    return rows
