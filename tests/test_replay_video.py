"""``hpe-eval replay`` re-simulates a recorded trial exactly; videos of a trial and of the demo (skipped without
an OpenGL context or the video extra)."""

from __future__ import annotations

import json

import pytest

from humanoid_push_envs.apps.evaluate import main as eval_main

SHORT = ["--env", "HumanoidPush/Stand-v0", "--env-kwargs", json.dumps({"model": "thesis72"}),
         "--settle-time", "0.3", "--recovery-window", "0.4", "--directions", "0", "--seeds", "0",
         "--impulses", "8,30", "--no-bisect", "--quiet", "--workers", "1"]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    assert eval_main(["--policy", "hpe_baselines.policies:pd_hold", *SHORT, "--out", str(out)]) == 0
    return out


def test_replay_equals_the_record(run, capsys):
    from humanoid_push_envs.apps.replay import replay, same
    from humanoid_push_envs.evaluation.results import EvaluationResult

    result = EvaluationResult.load(run / "results.json")
    for k in range(len(result.trials)):
        rec, again = replay(result, k)
        assert same(rec, again), (rec, again)
    assert eval_main(["replay", str(run), "--trial", "1"]) == 0
    assert "recorded" in capsys.readouterr().out
    assert eval_main(["replay", str(run), "--trial", "7"]) == 2  # out of range: says which trials exist


def _video(path) -> tuple[int, tuple[int, int]]:
    """(frame count, (width, height)) of a video, read with the ffmpeg that imageio-ffmpeg ships."""
    import imageio_ffmpeg

    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(path))
    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    gen.close()
    return frames, tuple(meta["size"])


def _needs_video():
    pytest.importorskip("imageio_ffmpeg")
    from humanoid_push_envs.apps.video import gl_available

    if not gl_available():
        pytest.skip("no OpenGL context (EGL/OSMesa) on this machine")


@pytest.mark.render
@pytest.mark.slow
def test_replay_video_has_the_frames(run, tmp_path):
    _needs_video()
    video = tmp_path / "trial.mp4"
    assert eval_main(["replay", str(run), "--trial", "0", "--video", str(video), "--fps", "20",
                      "--size", "160", "120"]) == 0
    n, size = _video(video)
    # 0.3 s settle + 0.1 s push + 0.4 s window + 0.05 s at 20 fps (one frame every 20 control steps)
    assert n == pytest.approx(0.85 * 20, abs=2)
    assert size == (160, 120)


@pytest.mark.render
@pytest.mark.slow
def test_demo_video(tmp_path):
    _needs_video()
    from humanoid_push_envs.apps.demo import main as demo_main

    video = tmp_path / "demo.mp4"
    assert demo_main(["--duration", "0.5", "--out", str(tmp_path), "--video", str(video)]) == 0
    assert _video(video)[0] == pytest.approx(0.5 * 50, abs=2)
