"""The TIGERs Mannheim pass pipeline (ETDP 2025) in vectorised numpy: models, generation,
filtering, rating and phase-based selection. Imports numpy only (no torch, pymunk or pygame)."""

__version__ = "0.1.0"
