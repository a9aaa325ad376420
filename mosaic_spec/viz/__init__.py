"""Pictures: Meshcat HTML pages of scenes and plans, and drawings of the mosaic graph."""
