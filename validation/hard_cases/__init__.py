"""Numerical stability on hard cases (README.md here; command: python -m validation.hard_cases)."""
