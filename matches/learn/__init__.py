"""Learning interfaces over the 3v3 match (needs the `[learn]` extra: pettingzoo, gymnasium).

    env = matches.learn.parallel_env(perception="oracle", seconds=60)     # PettingZoo ParallelEnv
    env = matches.learn.gym_env(perception="oracle", controlled="home_2") # Gymnasium, one robot
    env = gymnasium.make(GYM_ID, perception="oracle")                     # the same, registered

Options: `matches.learn.options.LearnOptions`; observation and action layout:
docs/researcher-guide.md ("Learning environments").
"""

from __future__ import annotations

from typing import Any

#: The Gymnasium id of the one-robot env (registered when this package is imported).
GYM_ID = "hsm-soccer/OneRobot-v0"


def parallel_env(render_mode: str | None = "rgb_array", **options: Any) -> Any:
    """A PettingZoo ParallelEnv over the match; options: LearnOptions' fields."""
    from .options import LearnOptions
    from .parallel import SoccerParallelEnv

    return SoccerParallelEnv(LearnOptions.from_kwargs(**options), render_mode=render_mode)


def gym_env(render_mode: str | None = None, **options: Any) -> Any:
    """A Gymnasium env controlling one robot (default home_2); options: LearnOptions' fields."""
    from .single import SoccerGymEnv

    return SoccerGymEnv(render_mode=render_mode, **options)


def _register() -> None:
    try:
        import gymnasium
    except ImportError:  # the [learn] extra is not installed: parallel_env/gym_env say so when called
        return
    if GYM_ID not in gymnasium.registry:
        gymnasium.register(id=GYM_ID, entry_point="matches.learn.single:SoccerGymEnv")


_register()
