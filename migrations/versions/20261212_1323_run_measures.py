"""Stored motor-skill measures of each processing run (run_measures), so a report over many
long sessions reads them instead of computing them again from the skeleton series.

Revision ID: 20261212_run_measures
Revises: 20261212_initial
Create Date: 2026-12-12 13:23:05.062077+00:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '20261212_run_measures'
down_revision: str | None = '20261212_initial'
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    op.create_table('run_measures',
    sa.Column('id', sa.Integer(), nullable=False),
    sa.Column('run_id', sa.Integer(), nullable=False),
    sa.Column('key', sa.String(length=64), nullable=False),
    sa.Column('payload', sa.JSON(), nullable=False),
    sa.Column('computed_at', sa.DateTime(), nullable=False),
    sa.ForeignKeyConstraint(['run_id'], ['processing_runs.id'], name=op.f('fk_run_measures_run_id_processing_runs'), ondelete='CASCADE'),
    sa.PrimaryKeyConstraint('id', name=op.f('pk_run_measures')),
    sa.UniqueConstraint('run_id', 'key', name='uq_run_measures_run_key')
    )


def downgrade() -> None:
    op.drop_table('run_measures')
