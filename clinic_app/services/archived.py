"""Archived patients stay out of sight: every list, measure and report leaves them out unless
the user asks for them (`--include-archived` on the command line, "Show archived" in the GUI).

Archiving deletes nothing (services.records.archive_patient); it says "this child's file is
closed". Naming an archived child explicitly (`metrics --child C017`, `report C017`) is
refused with a sentence that says how to include them, rather than silently answering as if
the record were open: a report of a closed file is a decision the user makes on purpose.
"""

from __future__ import annotations

from clinic_app.domain.errors import InvalidInput
from clinic_app.domain.patients import Patient


class ArchivedPatient(InvalidInput):
    """An archived patient was named where archived patients are left out."""


def refuse_archived(patient: Patient, include_archived: bool, what: str) -> None:
    """ArchivedPatient unless the patient is current or archived patients were asked for.

    `what` names where they are left out, in words ("session lists", "reports").
    """
    if patient.archived and not include_archived:
        raise ArchivedPatient(
            "{patient_code} is archived and left out of {what}: add --include-archived to "
            "include them, or restore the record first (clinic-app patients archive "
            "{patient_code} --restore).", patient_code=patient.code, what=what
        )
