"""What the motion layer may know about its robot: its own sensors, as plain arrays.

The record and its helpers live in robot_models (perception reads the same one); the top layer
fills it each control tick (robot_models/robot_io.py) and no simulator state crosses this boundary.
"""

from robot_models.proprioception import JOINTS, Proprioception, earth_up, quat_to_matrix

__all__ = ["JOINTS", "Proprioception", "earth_up", "quat_to_matrix"]
