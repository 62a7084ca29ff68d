"""clinic_app.persistence: SQLAlchemy models, the database and its migrations, repositories.

`database.open_database` opens (and upgrades, through `migrate`) a database; `migrate` knows
engines only, never the Database class. Repositories return domain values, never live rows.
Only clinic_app.services imports this package.
"""
