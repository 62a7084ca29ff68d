"""Who-is-who evidence and the person's own size: each track's role confidence and the reason
the cues gave (skeleton_tracks.role_confidence, role_reason), and the factor each chunk's
backend body was scaled by to the person's recorded height (skeleton_chunks.body_scale; 1 for
chunks stored before, whose bodies kept the backend's size).

Revision ID: 20261214_role_confidence
Revises: 20261212_run_measures
Create Date: 2026-12-14 23:30:00+00:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '20261214_role_confidence'
down_revision: str | None = '20261212_run_measures'
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    with op.batch_alter_table('skeleton_tracks', schema=None) as batch_op:
        batch_op.add_column(sa.Column('role_confidence', sa.Float(), nullable=True))
        batch_op.add_column(sa.Column('role_reason', sa.Text(), nullable=True))
    with op.batch_alter_table('skeleton_chunks', schema=None) as batch_op:
        batch_op.add_column(sa.Column('body_scale', sa.Float(), nullable=False,
                                      server_default=sa.text('1.0')))


def downgrade() -> None:
    with op.batch_alter_table('skeleton_chunks', schema=None) as batch_op:
        batch_op.drop_column('body_scale')
    with op.batch_alter_table('skeleton_tracks', schema=None) as batch_op:
        batch_op.drop_column('role_reason')
        batch_op.drop_column('role_confidence')
