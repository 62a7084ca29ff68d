"""clinic_app.services: the use cases, and the clinic they run in.

`clinic.Clinic` is the composition root (database, settings, pose backends), built once by the
command line, the GUI or the processing child and handed to what needs more than the database.
Requests are typed values: `processing.ProcessingOptions.from_settings(settings, **changes)`,
`domain.placement.PlacementSpec`, `domain.skeleton.TrackRole`. The GUI and the command line
reach persistence only through these modules (records, runs, maintenance, processing, ...);
an import-linter contract in pyproject.toml keeps it so.
"""
