"""Batches and measurements: tournaments, the ablation, the speed benchmark and the perception
evaluation."""
