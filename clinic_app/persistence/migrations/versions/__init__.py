"""Revisions, named by date: YYYYMMDD_HHMM_<slug>.py."""
