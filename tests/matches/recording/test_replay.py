"""The match log and `hsm-soccer replay`: any match's video, rendered after the fact from its log,
browser-playable, with the frames the options ask for, the same bytes twice; a killed match's log
still replays; a goal's highlight clip."""

import hashlib
import json
import os
import shutil

import numpy as np
import pytest

from matches.cli import main
from matches.play.match import MatchSetup, run_match
from matches.recording.match_log import LOG_NAME, MatchLog, _pack_qpos, _unpack_qpos, open_match_log
from matches.recording.replay import ReplayOptions, frame_times, replay
from matches.recording.video import probe_video
from matches.play.team_file import TeamFile

TWO = TeamFile(robots=2)
#: 2 robots a team, oracle, 1 s READY + 1 s SET + ~13 s PLAYING, with the video (rendered from
#: the log by its worker process) and no recording.
SHORT = dict(
    perception="oracle", rerun=False, video=True, home=TWO, away=TWO, seconds=15.0, ready_seconds=1.0, set_seconds=1.0
)


@pytest.fixture(scope="module")
def played(tmp_path_factory, goal_hook):
    folder = tmp_path_factory.mktemp("played")
    teleported: list[float] = []
    result = run_match(MatchSetup(seed=2, out_dir=str(folder), **SHORT), stop_when=goal_hook(teleported))
    assert teleported and result["goals"], "the test needs a goal to replay"
    return folder, result


def _sha(path) -> str:
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def test_qpos_packing_round_trips_to_the_log_unit():
    rng = np.random.default_rng(0)
    rows = np.cumsum(rng.normal(0, 0.01, (50, 37)), axis=0) + rng.uniform(-5, 5, 37)
    back = _unpack_qpos(_pack_qpos(rows), 50, 37)
    assert np.max(np.abs(back - rows)) <= 0.51e-5


def test_every_match_writes_a_log_of_the_whole_match_at_25_hz(played):
    folder, result = played
    log = open_match_log(str(folder))
    assert not log.truncated and log.rate_hz == 25.0
    assert log.end == pytest.approx(result["sim_seconds"], abs=0.05)
    assert log.frames_total == pytest.approx(25 * log.end, abs=2)
    frames = log.frames(log.start, log.end)
    assert np.all(np.diff(frames.times) > 0) and frames.qpos.shape == (log.frames_total, log.nq)
    assert log.model().nq == log.nq
    # The overlay text is there: the score after the goal, each robot's label.
    assert frames.boards[-1].score == (1, 0) and set(frames.labels[-1]) == set(log.robots)
    # Small enough to be on in every tournament match: well under 20 kB per simulated second.
    assert os.path.getsize(folder / LOG_NAME) / log.end < 20_000


def test_replay_renders_a_browser_playable_25_fps_video_the_same_bytes_twice(played, tmp_path):
    folder, _ = played
    log = open_match_log(str(folder))
    first, second = tmp_path / "a.mp4", tmp_path / "b.mp4"
    written = replay(str(folder), str(first), ReplayOptions())
    replay(str(folder), str(second), ReplayOptions())
    probe = probe_video(str(first))
    assert probe["codec"] == "h264" and (probe["width"], probe["height"]) == (960, 540)
    assert probe["frames"] == written["frames"]
    assert abs(probe["frames"] - 25 * (log.end - log.start)) <= 1
    assert _sha(first) == _sha(second), _first_difference(first, second)
    assert not os.path.exists(f"{first}.part")


def _first_difference(a, b) -> str:
    """Which decoded frames of two videos differ, and by how much: what a failure needs to be
    traced (this test failed once under load, cause not found: docs/matches.md)."""
    import av

    def frames(path):
        with av.open(str(path)) as container:
            return [f.to_ndarray(format="rgb24") for f in container.decode(container.streams.video[0])]

    fa, fb = frames(a), frames(b)
    differ = [k for k, (x, y) in enumerate(zip(fa, fb)) if not np.array_equal(x, y)]
    if not differ:
        return f"the bytes differ, every decoded frame is the same ({len(fa)} and {len(fb)} frames)"
    k = differ[0]
    delta = np.abs(fa[k].astype(int) - fb[k].astype(int))
    return (
        f"{len(differ)} of {min(len(fa), len(fb))} frames differ ({len(fa)} and {len(fb)} frames), "
        f"first {k}: max pixel difference {delta.max()}, {(delta.max(axis=2) > 0).sum()} pixels"
    )


def test_the_match_video_is_the_replay_of_its_log_at_25_fps(played, tmp_path):
    """match --video renders in a worker process from the log as it grows: the same frames, and
    the same bytes, as replaying the finished match with the video's camera."""
    folder, result = played
    video = probe_video(str(folder / "match.mp4"))
    assert video["codec"] == "h264" and abs(video["frames"] - 25 * result["sim_seconds"]) <= 1
    replay(str(folder), str(tmp_path / "follow.mp4"), ReplayOptions(camera="follow"))
    assert _sha(tmp_path / "follow.mp4") == _sha(folder / "match.mp4")


_PLAY = """async (src) => {
    const v = document.createElement('video');
    v.muted = true;
    v.src = src;
    document.body.appendChild(v);
    await new Promise((ok, fail) => {
        v.onloadeddata = ok;
        v.onerror = () => fail(new Error('video error ' + (v.error && v.error.code)));
    });
    await v.play();
    await new Promise(ok => setTimeout(ok, 800));
    return {duration: v.duration, width: v.videoWidth, height: v.videoHeight, time: v.currentTime};
}"""


def test_a_browser_plays_the_replay(played, tmp_path, browser):
    folder, _ = played
    path = tmp_path / "replay.mp4"
    written = replay(str(folder), str(path), ReplayOptions(t_from=3.0, t_to=9.0))
    (tmp_path / "page.html").write_text("<!doctype html><body></body>")
    page = browser.new_page()
    page.goto(f"file://{tmp_path / 'page.html'}")
    shown = page.evaluate(_PLAY, f"file://{path}")
    page.close()
    assert (shown["width"], shown["height"]) == (960, 540)
    assert shown["duration"] == pytest.approx(written["frames"] / 25, abs=0.1)
    assert shown["time"] > 0  # it played


def test_a_range_and_a_moving_camera_give_the_frames_asked_for(played, tmp_path):
    folder, _ = played
    options = ReplayOptions(camera="follow", t_from=9.0, t_to=13.0, fps=10)
    assert len(frame_times(open_match_log(str(folder)), options)) == 41
    written = replay(str(folder), str(tmp_path / "follow.mp4"), options)
    assert probe_video(str(tmp_path / "follow.mp4"))["frames"] == written["frames"] == 41
    wide = replay(str(folder), str(tmp_path / "wide.mp4"), ReplayOptions(t_from=9.0, t_to=13.0, fps=10))
    assert wide["frames"] == 41 and _sha(tmp_path / "wide.mp4") != _sha(tmp_path / "follow.mp4")
    replay(str(folder), str(tmp_path / "head.mp4"), ReplayOptions(camera="head:home_2", t_from=4.0, t_to=5.0))


def test_the_beliefs_overlay_draws_what_each_robot_believes(played, tmp_path):
    folder, _ = played
    log = open_match_log(str(folder))
    last = log.frames(log.end - 1, log.end).beliefs[-1]
    assert set(last) == set(log.robots)
    ball_x, ball_y, confidence, pose_x, pose_y, yaw = last["home_2"]  # oracle: it knows where all is
    assert confidence > 0.5 and abs(pose_x) < 5 and abs(pose_y) < 3.5
    plain = replay(str(folder), str(tmp_path / "plain.mp4"), ReplayOptions(t_from=9.0, t_to=9.4))
    marked = replay(str(folder), str(tmp_path / "marked.mp4"), ReplayOptions(t_from=9.0, t_to=9.4, beliefs=True))
    assert plain["frames"] == marked["frames"] and _sha(tmp_path / "plain.mp4") != _sha(tmp_path / "marked.mp4")


def test_a_killed_matchs_log_replays_up_to_its_last_whole_chunk(played, tmp_path):
    folder, _ = played
    torn = tmp_path / "torn"
    torn.mkdir()
    data = (folder / LOG_NAME).read_bytes()
    (torn / LOG_NAME).write_bytes(data[: len(data) - 200])  # the last chunk torn, as by a SIGKILL
    log = MatchLog(str(torn / LOG_NAME))
    whole = open_match_log(str(folder))
    assert log.truncated and 0 < log.frames_total < whole.frames_total
    written = replay(str(torn), str(tmp_path / "torn.mp4"), ReplayOptions(fps=5))
    assert written["truncated_log"] and written["to_s"] <= log.end


def test_a_match_with_a_goal_cuts_its_clip_and_its_report_shows_it(played):
    folder, result = played
    from matches.recording.highlights import read_highlights
    from matches.report import write_report
    from matches.report.match_report import match_links

    clips = [c for c in read_highlights(str(folder)) if c["kind"] == "goal"]
    assert [c["t"] for c in clips] == [g["t"] for g in result["goals"]]
    goal_t, end = clips[0]["t"], open_match_log(str(folder)).end
    seconds = min(goal_t + 3.0, end) - (goal_t - 6.0)  # 6 s before to 3 s after, or the match's end
    assert probe_video(str(folder / clips[0]["file"]))["frames"] == int(seconds * 25 + 1e-6) + 1
    html = open(write_report(str(folder))).read()
    assert 'src="highlights/goal_1.mp4"' in html
    assert 'href="seed_2/highlights/goal_1.mp4"' in str(match_links(str(folder), "seed_2"))


def test_highlights_give_a_clip_of_each_goal_linked_from_an_index(played, tmp_path):
    folder, result = played
    copy = tmp_path / "match"
    shutil.copytree(folder, copy)
    assert main(["replay", str(copy), "--highlights", "--before", "2", "--after", "1", "--fps", "10"]) == 0
    index = [c for c in json.loads((copy / "highlights" / "index.json").read_text()) if c["kind"] == "goal"]
    assert len(index) == len(result["goals"])
    clip = index[0]
    assert clip["t"] == result["goals"][0]["t"] and clip["team"] == "home"
    assert probe_video(str(copy / clip["file"]))["frames"] == clip["frames"] == 31


@pytest.mark.parametrize(
    "args, message",
    [
        (["--camera", "sky"], "is not a camera"),
        (["--camera", "robot:nobody"], "no robot 'nobody'"),
        (["--from", "5", "--to", "2"], "must be after --from"),
        (["--from", "500", "--to", "600"], "select nothing"),
        (["--out", "video.avi"], "ending in .mp4"),
    ],
)
def test_replay_bad_options_are_one_clear_line_and_exit_2(played, tmp_path, capsys, args, message):
    folder, _ = played
    if "--out" in args:
        args = ["--out", str(tmp_path / args[1])]
    assert main(["replay", str(folder), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1 and "Traceback" not in err


def test_replay_of_a_folder_without_a_log_says_why(tmp_path, capsys):
    assert main(["replay", str(tmp_path)]) == 2
    assert "has no match log" in capsys.readouterr().err


def test_highlights_take_goals_and_shots_leaving_a_goals_own_shot_to_its_clip(tmp_path):
    from matches.recording.highlights import moments_of

    (tmp_path / "result.json").write_text(
        json.dumps(
            {
                "goals": [{"t": 20.0, "team": "home", "scorer": "home_2", "half": 1}],
                "shot_events": [
                    {"t": 17.5, "team": "home", "robot": "home_2"},
                    {"t": 40.0, "team": "away", "robot": "away_2"},
                    {"t": 19.0, "team": "away", "robot": "away_3"},
                ],
            }
        )
    )
    moments = moments_of(str(tmp_path), before_s=6.0)
    assert [(m["kind"], m["t"]) for m in moments] == [("shot", 19.0), ("goal", 20.0), ("shot", 40.0)]
