"""One controller on many seeds: a row per seed, the same on any number of workers, cached."""

import pytest

from medaextra.control import presets
from medaextra.experiments import replicates as R


def test_rows_per_seed_on_one_and_two_workers_and_from_the_cache(tmp_path):
    p = presets.preset("corrected", alpha=0.1)
    one = R.walk_seeds(p, [2, 1], seconds=5.0, jobs=1)
    two = R.walk_seeds(p, [1, 2, 2], seconds=5.0, jobs=2, cache_dir=tmp_path)
    assert list(one.index) == [1, 2] and one.equals(two)
    again = R.walk_seeds(p, [1, 2], seconds=5.0, jobs=2, cache_dir=tmp_path)
    assert again.equals(one)
    row = one.loc[1]
    assert 0.0 <= row["contact_fraction"] <= 1.0 and 0.0 <= row["agreement"] <= 1.0
    assert row["heading_rate_deg_s"] == pytest.approx(abs(row["heading_change_deg"]) / (5.0 - p.learning_start_s),
                                                     rel=1e-2)
    assert row["alpha_fore"] == pytest.approx((row["alpha_RF"] + row["alpha_LF"]) / 2)
    assert row["alpha_RF"] == pytest.approx(0.1)  # fixed alpha
    assert one.loc[1, "distance_m"] != one.loc[2, "distance_m"]  # two seeds, two walks


@pytest.mark.parametrize("seeds", [[], [-1], [1.5], "12", None])
def test_bad_seeds_are_refused(seeds):
    with pytest.raises(ValueError, match="walk_seeds"):
        R.walk_seeds(presets.preset("corrected", alpha=0.1), seeds, seconds=1.0)
