"""A short version of the localization check: a few seconds of walking with the real camera."""

from matches.experiments.perception_eval import localization_check


def test_short_walk_stays_localised():
    r = localization_check(seconds=8.0, seed=2)
    assert r["posts_detected"] > 10
    assert r["pose_error_max_m"] < 0.3
