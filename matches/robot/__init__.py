"""One robot's wiring in a match: its agent (perception, brain, motion), the virtual sensors its
behaviours read (the perceiver) and the team messages between robots."""
