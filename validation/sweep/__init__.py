"""Design-space sweep: maps and page (validation/sweep/maps.py, report.py)."""
