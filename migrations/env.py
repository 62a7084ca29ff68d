"""Alembic environment: run from code (clinic_app.persistence.migrate) or from `alembic` at the
repository root. Batch mode (render_as_batch) because SQLite can ALTER almost nothing in place.
"""

from __future__ import annotations

from alembic import context

from clinic_app.persistence.models import Base

config = context.config
target_metadata = Base.metadata


def _configure_and_run(connection) -> None:  # type: ignore[no-untyped-def]
    context.configure(
        connection=connection,
        target_metadata=target_metadata,
        render_as_batch=True,
        compare_type=True,
    )
    with context.begin_transaction():
        context.run_migrations()


def run_migrations_online() -> None:
    connection = config.attributes.get("connection")
    if connection is not None:
        _configure_and_run(connection)
        return
    # `alembic ...` on the command line: the URL from alembic.ini, CLINIC_DB_URL or the default.
    from clinic_app.persistence import migrate
    from clinic_app.persistence.database import create_db_engine, default_db_url, normalise_url

    url = config.get_main_option("sqlalchemy.url") or default_db_url()
    engine = create_db_engine(normalise_url(url))
    try:
        with migrate.migration_connection(engine) as conn:
            _configure_and_run(conn)
    finally:
        engine.dispose()


if context.is_offline_mode():
    context.configure(
        url=config.get_main_option("sqlalchemy.url"),
        target_metadata=target_metadata,
        render_as_batch=True,
        literal_binds=True,
    )
    with context.begin_transaction():
        context.run_migrations()
else:
    run_migrations_online()
