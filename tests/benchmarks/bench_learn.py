"""Learning interfaces benchmark (issue 18): environment throughput and a policy team's scoring.

    MUJOCO_GL=egl .venv/bin/python tests/benchmarks/bench_learn.py throughput [--seconds 60]
        [--perception oracle camera] [--json FILE]
    MUJOCO_GL=egl .venv/bin/python tests/benchmarks/bench_learn.py score [--seeds 1 2 3 4 5]
        [--perception camera] [--seconds 180] [--json FILE]

throughput: one 60 s episode per policy (random, scripted walk to the ball) controlling home_2 in
the Gymnasium env, and one with all six robots in the ParallelEnv (random); agent steps per wall
second beside the real-time factor of the same match played by `run_match` alone (no env).
score: the team of docs/examples/policy_attacker.toml (the Attacker's WalkToBall a
PolicyBehavior over the scripted policy) against a team that stands still; the time of its
first goal within `--seconds`, per seed. One process, one match at a time.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)
POLICY_TEAM = os.path.join(ROOT, "docs", "examples", "policy_attacker.toml")


def _episode(env, policies: dict, agents: list[str]) -> dict:
    """Plays one episode to its end; steps, wall seconds of the steps, simulated seconds."""
    obs, _ = env.reset(seed=1)
    start, steps, info = time.perf_counter(), 0, {}
    while True:
        actions = {a: policies[a](obs[a]) for a in agents}
        obs, _, term, trunc, info = env.step(actions)
        steps += 1
        a = agents[0]
        if term[a] or trunc[a]:
            break
    wall = time.perf_counter() - start
    return {
        "decisions": steps,
        "agent_steps": steps * len(agents),
        "wall_s": round(wall, 2),
        "agent_steps_per_s": round(steps * len(agents) / wall, 1),
        "sim_end_s": info[agents[0]]["sim_time"],
        "touches": sum(info[a]["ball_touches"] for a in agents),
    }


def throughput(seconds: float, perception: str) -> dict:
    import matches.learn as learn
    from matches.learn.policies import RandomPolicy, walk_to_ball
    from matches.play.match import run_match
    from matches.learn.options import LearnOptions

    out: dict = {"perception": perception, "seconds": seconds}
    options = LearnOptions(perception=perception, seconds=seconds, end_on_goal=False)
    start = time.perf_counter()
    result = run_match(options.match_setup(1))
    out["match_only"] = {
        "wall_s": round(time.perf_counter() - start, 2),
        "real_time_factor": result["real_time_factor"],
    }
    for name, make in (("random", None), ("scripted", walk_to_ball)):
        env = learn.parallel_env(perception=perception, seconds=seconds, controlled=("home_2",), end_on_goal=False)
        policy = make or RandomPolicy(env.action_space("home_2"), seed=1)
        out[f"one_robot_{name}"] = _episode(env, {"home_2": policy}, ["home_2"])
        env.close()
    env = learn.parallel_env(perception=perception, seconds=seconds, end_on_goal=False)
    agents = list(env.possible_agents)
    out["six_robots_random"] = _episode(
        env, {a: RandomPolicy(env.action_space(a), seed=k) for k, a in enumerate(agents)}, agents
    )
    env.close()
    return out


def score(seeds: list[int], perception: str, seconds: float) -> dict:
    from matches.play.match import MatchSetup, run_match
    from matches.play.team_file import TeamFile, load_team_file

    rows = []
    for seed in seeds:
        setup = MatchSetup(
            seconds=seconds,
            seed=seed,
            perception=perception,
            rerun=False,
            home=load_team_file(POLICY_TEAM),
            away=TeamFile(brain="stand"),
        )
        start = time.perf_counter()
        result = run_match(setup, stop_when=lambda runner: runner.referee.score["home"] > 0)
        goals = result["goals"]
        rows.append(
            {
                "seed": seed,
                "scored": bool(goals),
                "goal_t": goals[0]["t"] if goals else None,
                "wall_s": round(time.perf_counter() - start, 1),
            }
        )
        print(json.dumps(rows[-1]), flush=True)
    return {
        "perception": perception,
        "seconds": seconds,
        "seeds": rows,
        "scored": sum(r["scored"] for r in rows),
        "of": len(rows),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    t = sub.add_parser("throughput")
    t.add_argument("--seconds", type=float, default=60.0)
    t.add_argument("--perception", nargs="+", default=["oracle", "camera"])
    s = sub.add_parser("score")
    s.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    s.add_argument("--perception", default="camera")
    s.add_argument("--seconds", type=float, default=180.0)
    for p in (t, s):
        p.add_argument("--json")
    args = ap.parse_args()
    if args.what == "throughput":
        report = {"runs": [throughput(args.seconds, p) for p in args.perception]}
    else:
        report = score(args.seeds, args.perception, args.seconds)
    text = json.dumps(report, indent=2)
    print(text)
    if args.json:
        with open(args.json, "w") as fh:
            fh.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
