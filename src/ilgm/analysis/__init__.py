"""Measures over trials: grasp classes, orientation mismatch, summaries."""
