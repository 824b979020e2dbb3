"""A manager started afresh on its old placo models moves the robot exactly as a new one would.

The referee places robots at half time and after penalties, and each placement starts the robot's
motion afresh; loading placo models anew there leaked native memory for good (issue 19), so the
models are reused, and what placo keeps in a model between solves must not leak into the motion.
"""

import numpy as np

from gait import MotionManager, MotionMode, reset_placo_random
from gait.drills.runner import DrillRunner
from robot_models.bench import RobotBench


def _trajectory(renew) -> np.ndarray:
    """Kicks and walks, with the manager replaced mid-walk; the bench's qpos every tick."""
    reset_placo_random()
    sim = RobotBench()
    runner = DrillRunner(sim)
    out = []

    def run(seconds: float, gait=(0.0, 0.0, 0.0)) -> None:
        for _ in range(int(round(seconds / 0.01))):
            runner.tick(gait)
            out.append(sim.data.qpos.copy())

    def kick() -> None:
        for _ in range(200):
            runner.tick((0.0, 0.0, 0.0), "forward_left")
            out.append(sim.data.qpos.copy())
            if runner.manager.mode is MotionMode.KICKING:
                return

    run(1.0)
    kick()
    run(3.5)
    run(2.3, (0.12, 0.02, 0.2))
    runner.manager = renew(runner.manager)  # mid-step: the model's support foot is not a loaded one's
    run(2.0)
    kick()
    run(3.8)
    run(3.0, (0.12, -0.02, 0.2))
    run(2.0)
    return np.array(out)


def test_afresh_reuses_the_placo_models():
    old = MotionManager()
    new = old.afresh()
    assert new.walk.robot is old.walk.robot
    assert new.kick_solver.robot is old.kick_solver.robot
    assert new.walk is not old.walk and new.state is not old.state


def test_afresh_moves_the_robot_exactly_as_a_new_manager():
    new = _trajectory(lambda m: MotionManager(m.desc, m.config))
    afresh = _trajectory(lambda m: m.afresh())
    assert not np.isnan(new).any()
    # Bitwise: a match after a placement must play as it did when the models were loaded anew.
    assert np.array_equal(new, afresh), np.abs(new - afresh).max()
