"""Alembic migrations of the clinic database (shipped inside the package, so wheels carry them)."""
