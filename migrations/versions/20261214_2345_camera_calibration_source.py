"""Cameras: their kind (a field-of-view prior) and where their intrinsics came from.

Intrinsics stored before this revision were typed in or read from a calibration file, so
they are marked "manual": they win over a calibration from the people's heights.

Revision ID: 20261214_camera_calibration
Revises: 20261214_role_confidence
Create Date: 2026-12-14 23:45:00+00:00
"""

from __future__ import annotations

from collections.abc import Sequence

import sqlalchemy as sa
from alembic import op

revision: str = '20261214_camera_calibration'
down_revision: str | None = '20261214_role_confidence'
branch_labels: str | Sequence[str] | None = None
depends_on: str | Sequence[str] | None = None


def upgrade() -> None:
    with op.batch_alter_table('cameras', schema=None) as batch_op:
        batch_op.add_column(sa.Column('kind', sa.String(length=32), nullable=True))
        batch_op.add_column(sa.Column('calibration_source', sa.String(length=32), nullable=True))
        batch_op.add_column(sa.Column('calibration', sa.JSON(), nullable=True))
    op.execute("UPDATE cameras SET calibration_source = 'manual' WHERE fx IS NOT NULL")


def downgrade() -> None:
    with op.batch_alter_table('cameras', schema=None) as batch_op:
        batch_op.drop_column('calibration')
        batch_op.drop_column('calibration_source')
        batch_op.drop_column('kind')
