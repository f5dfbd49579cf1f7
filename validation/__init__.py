"""Validation harness: the reduced and the full carriage model side by side (python -m validation.run_all)."""
