"""The pitch is described once (robot_models/pitch.py): no other module writes a field or ball
number of its own, and the behaviours' field dimensions are the pitch's."""

import ast
import os

from behaviors.soccer import FieldDims
from matches.robot.perceiver import field_dims
from robot_models.pitch import BallSpec, FieldSpec

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LAYERS = ("robot_models", "gait", "perception", "behaviors", "matches")
#: Names that mean a pitch dimension wherever they are given a number.
PITCH_NAMES = {
    "half_length",
    "half_width",
    "length",
    "width_m",
    "goal_width",
    "goal_inner_width",
    "goal_half_width",
    "goal_height",
    "goal_depth",
    "post_diameter",
    "post_height",
    "line_width",
    "ball_radius",
    "ball_diameter",
    "centre_circle_diameter",
    "centre_circle_radius",
    "goal_area_depth",
    "goal_area_width",
    "goal_area_length",
    "goal_area_half_width",
    "penalty_area_depth",
    "penalty_area_width",
    "penalty_area_length",
    "penalty_area_half_width",
    "penalty_mark_distance",
}
#: The one description, and the behaviours' stand-alone defaults, which the test below keeps equal to it.
ALLOWED = {os.path.join("robot_models", "pitch.py"), os.path.join("behaviors", "soccer", "sensors.py")}


def _numbers_given_to_pitch_names(tree: ast.AST) -> list[tuple[int, str]]:
    found = []

    def number(node) -> bool:
        if isinstance(node, ast.UnaryOp):
            node = node.operand
        return (
            isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool)
        )

    for node in ast.walk(tree):
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and node.value is not None:
            if node.target.id in PITCH_NAMES and number(node.value):
                found.append((node.lineno, node.target.id))
        elif isinstance(node, ast.Assign):
            for target in node.targets:
                name = target.id if isinstance(target, ast.Name) else getattr(target, "attr", None)
                if name in PITCH_NAMES and number(node.value):
                    found.append((node.lineno, name))
        elif isinstance(node, ast.keyword) and node.arg in PITCH_NAMES and number(node.value):
            found.append((node.value.lineno, node.arg))
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            args = node.args.args + node.args.kwonlyargs
            defaults = (
                [None] * (len(node.args.args) - len(node.args.defaults)) + node.args.defaults + node.args.kw_defaults
            )
            for arg, default in zip(args, defaults):
                if default is not None and arg.arg in PITCH_NAMES and number(default):
                    found.append((default.lineno, arg.arg))
    return found


def test_no_module_but_the_pitch_writes_a_field_or_ball_number():
    written = []
    for layer in LAYERS:
        for folder, _, files in os.walk(os.path.join(ROOT, layer)):
            for name in files:
                if not name.endswith(".py"):
                    continue
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, ROOT)
                if rel in ALLOWED:
                    continue
                with open(path, encoding="utf-8") as fh:
                    tree = ast.parse(fh.read(), filename=rel)
                written += [f"{rel}:{line} {what}" for line, what in _numbers_given_to_pitch_names(tree)]
    assert written == [], "pitch numbers written outside robot_models/pitch.py: " + ", ".join(written)


def test_the_checker_finds_a_second_copy():
    tree = ast.parse(
        "class X:\n    ball_radius: float = 0.075\n\ndef f(goal_width=2.6):\n    pass\ng(half_length=4.5)\n"
    )
    assert sorted(what for _, what in _numbers_given_to_pitch_names(tree)) == [
        "ball_radius",
        "goal_width",
        "half_length",
    ]


def test_the_behaviours_field_is_the_pitch():
    assert field_dims(FieldSpec(), BallSpec()) == FieldDims()
    bigger = field_dims(FieldSpec(length=14.0, width=9.0, goal_width=2.6), BallSpec())
    assert (bigger.half_length, bigger.half_width) == (7.0, 4.5)


def test_perception_reads_the_match_pitch():
    from perception.field_model import FieldLandmarks
    from perception.goal_detector import GoalDetectorConfig
    from perception.pipeline import FrameConfig

    pitch = FieldSpec(length=14.0, width=9.0, goal_width=2.6, post_diameter=0.12)
    frame = FrameConfig().for_pitch(pitch, BallSpec(diameter=0.14))
    assert frame.goal.goal_width == 2.6 + 0.12 and frame.goal.post_diameter == 0.12
    assert frame.ball.ball_radius == 0.07
    assert FieldLandmarks(pitch).half_length == 7.0
    assert GoalDetectorConfig().goal_width == FieldSpec().goal_width + FieldSpec().post_diameter
