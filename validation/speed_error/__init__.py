"""Speed against error on the smoke pile (README.md here; command: python -m validation.speed_error)."""
