"""The localization figures of matches (perception-eval --localization-matches): what each key
counts, on hand-made samples (the matches themselves are a benchmark, docs/perception.md)."""

import pytest

from matches.experiments.localization_eval import LocalizationEvalConfig, MatchLocalization, _Kidnap, summarize


def test_figures_count_what_their_names_say():
    cfg = LocalizationEvalConfig()
    a = MatchLocalization(seed=0, set_t=20.0, localized_at={"r1": 2.0, "r2": None, "r3": 8.0})
    a.play_errors = [0.05] * 91 + [2.0] * 9  # under 5 % of all samples: above the 95th percentile
    a.wrong_half = 3
    a.kidnaps = [_Kidnap("r1", 40.0, recovered_at=52.0), _Kidnap("r2", 40.0, recovered_at=None)]
    b = MatchLocalization(seed=1, set_t=18.0, localized_at={"r1": 1.0})
    b.play_errors = [0.1] * 100
    b.kidnaps = [_Kidnap("r1", 30.0, recovered_at=55.0)]  # back, but after more than 20 s
    b.mirrors = [_Kidnap("r3", 30.0, recovered_at=33.5)]
    out = summarize([a, b], cfg)
    assert out["robots_at_set"] == 4 and out["localized_before_set_share"] == pytest.approx(0.75)
    assert out["localized_before_set_median_s"] == pytest.approx(2.0)
    assert out["pose_error_median_m"] == pytest.approx(0.1) and out["pose_error_p95_m"] == pytest.approx(0.1)
    assert out["wrong_half_share"] == pytest.approx(3 / 200)
    assert out["kidnaps"] == 3 and out["kidnap_recovered_share"] == pytest.approx(1 / 3)
    assert out["kidnap_recovery_s"] == [12.0, None, 25.0]
    assert out["mirrors"] == 1 and out["mirror_recovered_share"] == 1.0 and out["mirror_recovery_s"] == [3.5]


def test_a_config_whose_kidnap_cannot_be_followed_is_refused():
    with pytest.raises(ValueError, match="play_seconds"):
        LocalizationEvalConfig(play_seconds=30.0)
