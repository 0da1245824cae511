"""Figures of runs and reproductions: grasps, learning curves, the paper's figures, stills,
animations and the interactive 3D page. A package (not a namespace) so that the import
contract (pyproject.toml) sees it."""
