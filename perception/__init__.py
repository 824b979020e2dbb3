"""Perception: head-camera rendering, OpenCV detection, ground projection and the world model."""
