"""The match itself: its set-up (team files, MatchSetup), the loop (runner: clock, faults,
checkpoints), and what it counts (stats, play figures, timeline, halves) into result.json."""
