"""The real-time image measured against the path-traced truth: compare and fit."""
