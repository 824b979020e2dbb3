"""Watching a match as it plays: `match --live web` serves rerun's web viewer, which a browser
opens and which streams the match from it; the recording on disk is written as without --live.
And `hsm-soccer view DIR` serves a finished match's recording the same way."""

import os
import re
import signal
import socket
import subprocess
import sys
import time

import pytest

from matches.cli import main


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _read_address(process: subprocess.Popen, pattern: str, timeout_s: float = 60.0) -> str:
    """The address the command prints (on stderr for match, stdout for view), waiting for it."""
    deadline = time.monotonic() + timeout_s
    seen = []
    stream = process.stderr if process.stderr is not None else process.stdout
    while time.monotonic() < deadline:
        line = stream.readline()
        if not line:
            if process.poll() is not None:
                break
            continue
        seen.append(line)
        found = re.search(pattern, line)
        if found:
            return found.group(1)
    raise AssertionError(f"no address printed; the command said: {''.join(seen)[-2000:]}")


def _viewer_streams(browser, url: str) -> dict:
    """Opens `url`; waits until rerun's viewer (its wasm app on a canvas) is running and has
    opened the recording's stream. Returns what it saw."""
    page = browser.new_page()
    responses: list[tuple[str, int]] = []
    page.on("response", lambda r: responses.append((r.url, r.status)))
    page.goto(url)
    page.wait_for_load_state("load")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        canvas = page.evaluate(
            "() => { const c = document.getElementById('the_canvas_id');"
            " return c ? c.getBoundingClientRect().width : 0; }"
        )
        wasm = any(u.endswith("re_viewer_bg.wasm") and s == 200 for u, s in responses)
        stream = any("MessageProxyService/ReadMessages" in u and s == 200 for u, s in responses)
        if canvas > 0 and wasm and stream:
            break
        time.sleep(0.5)
    title = page.title()
    page.close()
    return {"title": title, "canvas_width": canvas, "wasm": wasm, "stream": stream}


def test_live_web_streams_the_match_to_rerun_s_web_viewer_in_a_browser(tmp_path, browser):
    web, grpc = _free_port(), _free_port()
    out = tmp_path / "live"
    match = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "matches.cli",
            "match",
            "--seconds",
            "30",
            "--perception",
            "oracle",
            "--seed",
            "4",
            "--live",
            "web",
            "--live-port",
            str(web),
            "--live-grpc-port",
            str(grpc),
            "--out",
            str(out),
            "--no-report",
            "--no-log",
        ],
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
        env={**os.environ, "MUJOCO_GL": "egl"},
    )
    try:
        url = _read_address(match, r"live: open (http://\S+)")
        assert url.startswith(f"http://127.0.0.1:{web}/") and f"%3A{grpc}%2Fproxy" in url
        seen = _viewer_streams(browser, url)
        assert seen == {"title": "Rerun Viewer", "canvas_width": seen["canvas_width"], "wasm": True, "stream": True}
        assert seen["canvas_width"] > 100
        assert match.poll() is None, "the viewer connected after the match ended: the test proves nothing"
        assert match.wait(timeout=600) == 0
    finally:
        if match.poll() is None:
            match.kill()
    assert (out / "match.rrd").stat().st_size > 100_000 and (out / "result.json").is_file()


def test_view_serves_a_finished_match_s_recording_to_the_web_viewer(tmp_path, browser):
    folder = tmp_path / "played"
    assert (
        main(["match", "--seconds", "3", "--perception", "oracle", "--out", str(folder), "--no-report", "--no-log"])
        == 0
    )
    web, grpc = _free_port(), _free_port()
    view = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "matches.cli",
            "view",
            str(folder),
            "--web",
            "--port",
            str(web),
            "--grpc-port",
            str(grpc),
        ],
        stdout=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        url = _read_address(view, r"open (http://\S+)")
        seen = _viewer_streams(browser, url)
        assert seen["title"] == "Rerun Viewer" and seen["wasm"] and seen["stream"]
    finally:
        os.killpg(view.pid, signal.SIGTERM)
        view.wait(timeout=30)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--live", "tv"], "give native, web"),
        (["--live", "web", "--live-port", "80"], "between 1024 and 65535"),
        (["--live", "web", "--live-port", "9999", "--live-grpc-port", "9999"], "give two ports"),
    ],
)
def test_bad_live_options_are_one_clear_line(tmp_path, capsys, args, message):
    assert main(["match", "--seconds", "2", "--out", str(tmp_path / "m"), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1


def test_a_port_in_use_is_said_before_the_match_starts(tmp_path, capsys):
    with socket.socket() as held:
        held.bind(("127.0.0.1", 0))
        held.listen()
        port = held.getsockname()[1]
        assert (
            main(
                [
                    "match",
                    "--seconds",
                    "2",
                    "--perception",
                    "oracle",
                    "--out",
                    str(tmp_path / "m"),
                    "--live",
                    "web",
                    "--live-grpc-port",
                    str(port),
                    "--live-port",
                    str(_free_port()),
                ]
            )
            == 2
        )
    assert "the port is in use" in capsys.readouterr().err
    assert not (tmp_path / "m" / "result.json").exists()


def test_view_without_a_recording_says_why(tmp_path, capsys):
    assert main(["view", str(tmp_path)]) == 2
    assert "does not exist" in capsys.readouterr().err
