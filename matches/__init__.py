"""The top layer: owns the world, the clock and the referee, and wires the robot-side layers together."""
