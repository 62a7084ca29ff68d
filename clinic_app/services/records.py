"""Record keeping use cases: patients, their heights, therapy sessions and the audit log.

The command line and the GUI call these. Each validates its input first (one clear sentence per
problem, as a domain error) and then makes its change and the change's audit row in one
transaction, so nothing is half-stored. Recordings, cameras and focal models live in
clinic_app.services.equipment and are re-exported here, so callers need one module.
"""

from __future__ import annotations

import datetime as dt
from typing import Any

from clinic_app.domain.errors import DuplicateError, InvalidInput, NotFound
from clinic_app.domain.patients import HeightRecord, HeightSource, Patient, Role, height_on
from clinic_app.domain.sessions import TherapySession
from clinic_app.persistence import audit, records
from clinic_app.persistence.audit import AuditEntry
from clinic_app.persistence.database import Database
from clinic_app.services import _validate as v
from clinic_app.services.equipment import (  # noqa: F401 - re-exported for callers
    active_focal_model,
    add_camera,
    get_camera,
    get_recording,
    import_recording,
    list_cameras,
    list_focal_models,
    list_recordings,
    save_focal_model,
)

__all__ = [
    "AuditEntry",
    "active_focal_model",
    "add_camera",
    "add_height",
    "archive_patient",
    "audit_log",
    "correct_height",
    "create_session",
    "delete_height",
    "get_camera",
    "get_patient",
    "get_recording",
    "get_session",
    "height_on_date",
    "import_recording",
    "list_cameras",
    "list_focal_models",
    "list_heights",
    "list_patients",
    "list_recordings",
    "list_sessions",
    "register_patient",
    "save_focal_model",
    "update_patient",
]

NOTES_MAX = 10_000
ACTIVITY_MAX = 200
#: Fields of a patient that update_patient may change (the code is the identity: not here).
EDITABLE = ("role", "birth_year_month", "sex", "notes")

# -- patients -------------------------------------------------------------------------------


def register_patient(
    db: Database,
    code: str,
    role: Role | str,
    *,
    birth_year_month: str | None = None,
    sex: str | None = None,
    notes: str = "",
) -> Patient:
    """A new child or therapist, known by a pseudonymous code (DuplicateError if taken).

    The code must follow the pseudonym pattern (_validate.new_code) and differ from every
    stored code in more than letter case (c017 beside C017 would be two children's records
    that a therapist reads as one).
    """
    clean_code = v.new_code(code)
    sex_value = v.sex(sex)
    values: dict[str, Any] = {
        "code": clean_code,
        "role": v.role(role).value,
        "birth_year_month": v.birth_year_month(birth_year_month),
        "sex": sex_value.value if sex_value else None,
        "notes": v.text(notes, "notes", NOTES_MAX),
        "archived": False,
    }
    with db.session() as s:
        twin = records.code_twin(s, clean_code)
        if twin is not None:
            raise DuplicateError(
                "A patient with code {twin!r} already exists; choose another code or use the "
                "existing record.", twin=twin
            )
        patient = records.insert_patient(s, **values)
        audit.record(s, entity="patient", entity_id=patient.id, action="create",
                     patient_code=patient.code, after=patient)
        return patient


def update_patient(db: Database, code: str, /, **changes: Any) -> Patient:
    """Change a patient's role, birth month, sex or notes (audited)."""
    unknown = sorted(set(changes) - set(EDITABLE))
    if unknown:
        raise InvalidInput(
            "Cannot change {unknown} of a patient; changeable: {editable}.",
            unknown=', '.join(unknown), editable=', '.join(EDITABLE)
        )
    clean: dict[str, Any] = {}
    if "role" in changes:
        clean["role"] = v.role(changes["role"]).value
    if "birth_year_month" in changes:
        clean["birth_year_month"] = v.birth_year_month(changes["birth_year_month"])
    if "sex" in changes:
        sex = v.sex(changes["sex"])
        clean["sex"] = sex.value if sex else None
    if "notes" in changes:
        clean["notes"] = v.text(changes["notes"], "notes", NOTES_MAX)
    return _change_patient(db, code, clean, "update")


def erase_patient(db: Database, code: str) -> dict[str, Any]:
    """Erase every row about a patient, in one transaction (persistence.erasure).

    Returns the counts removed and the video files of the erased sessions, which the
    database never owned: the caller tells the user to delete them.
    """
    from clinic_app.persistence.erasure import erase_patient as erase
    from clinic_app.persistence.erasure import wipe_freed_pages

    with db.session() as s:
        done = erase(s, v.code(code))
    wipe_freed_pages(db)
    return done


def archive_patient(db: Database, code: str, archived: bool = True) -> Patient:
    """Hide a patient from lists (nothing is deleted); archived=False restores them."""
    return _change_patient(db, code, {"archived": bool(archived)},
                           "archive" if archived else "restore")


def _change_patient(db: Database, code: str, clean: dict[str, Any], action: str) -> Patient:
    with db.session() as s:
        before, after = records.update_patient(s, v.code(code), clean)
        audit.record(s, entity="patient", entity_id=after.id, action=action,
                     patient_code=after.code, before=before, after=after)
        return after


def get_patient(db: Database, code: str) -> Patient:
    with db.session(write=False) as s:
        return records.get_patient(s, str(code).strip())


def list_patients(
    db: Database,
    *,
    role: Role | str | None = None,
    search: str | None = None,
    include_archived: bool = False,
) -> list[Patient]:
    """Patients by code; `search` matches part of the code or notes, ignoring case."""
    role_value = v.role(role).value if role is not None else None
    search = search.replace("\x00", "") if search else search  # no stored text holds a NUL
    with db.session(write=False) as s:
        return records.list_patients(s, role=role_value, search=search,
                                     include_archived=include_archived)


# -- heights --------------------------------------------------------------------------------


def add_height(
    db: Database,
    code: str,
    measured_on: dt.date | str,
    height_m: float,
    source: HeightSource | str = HeightSource.MEASURED,
) -> HeightRecord:
    """A height in metres measured (or reported) on a date; children grow, so there are many."""
    day = v.past_date(measured_on, "measurement date")
    h = v.height_m(height_m)
    src = v.height_source(source)
    with db.session() as s:
        patient = records.get_patient(s, str(code).strip())
        if patient.archived:
            raise InvalidInput("{patient_code} is archived; restore them first (clinic-app "
                               "patients archive {patient_code} --restore) to add a height.",
                               patient_code=patient.code)
        _not_before_birth(patient, day, "measurement date")
        rec = records.insert_height(s, patient.id, day, h, src.value)  # type: ignore[arg-type]
        audit.record(s, entity="height", entity_id=rec.id, action="create",
                     patient_code=patient.code, after=rec)
        return rec


def correct_height(
    db: Database,
    height_id: int,
    *,
    height_m: float | None = None,
    measured_on: dt.date | str | None = None,
) -> HeightRecord:
    """Fix a mistyped height or date (audited: the old value stays in the audit log)."""
    changes: dict[str, Any] = {}
    if height_m is not None:
        changes["height_m"] = v.height_m(height_m)
    if measured_on is not None:
        changes["measured_on"] = v.past_date(measured_on, "measurement date")
    if not changes:
        raise InvalidInput("Nothing to correct: give a new height, a new date, or both.")
    with db.session() as s:
        current = records.height(s, int(height_id))
        patient = records.patient_by_id(s, current.patient_id)
        assert patient is not None
        if "measured_on" in changes:
            _not_before_birth(patient, changes["measured_on"], "measurement date")
        before, after = records.update_height(s, int(height_id), changes)
        audit.record(s, entity="height", entity_id=after.id, action="update",
                     patient_code=patient.code, before=before, after=after)
        return after


def delete_height(db: Database, height_id: int) -> HeightRecord:
    """Remove a height record entered by mistake (audited); returns what was removed."""
    with db.session() as s:
        gone = records.delete_height(s, int(height_id))
        patient = records.patient_by_id(s, gone.patient_id)
        audit.record(s, entity="height", entity_id=gone.id, action="delete",
                     patient_code=patient.code if patient else None, before=gone)
        return gone


def list_heights(db: Database, code: str) -> list[HeightRecord]:
    """A patient's heights, oldest first."""
    with db.session(write=False) as s:
        patient = records.get_patient(s, str(code).strip())
        return records.heights_of(s, int(patient.id))  # type: ignore[arg-type]


def height_on_date(db: Database, patient_id: int, day: dt.date) -> HeightRecord | None:
    """The height valid on `day` (latest on or before it, else the earliest after; see
    domain.patients.height_on); None when the patient has no height on record."""
    with db.session(write=False) as s:
        if records.patient_by_id(s, patient_id) is None:
            raise NotFound("There is no patient {patient_id}.", patient_id=patient_id)
        return height_on(records.heights_of(s, patient_id), day)


def _not_before_birth(patient: Patient, day: dt.date, what: str) -> None:
    born = v.first_day(patient.birth_year_month)
    if born is not None and day < born:
        raise InvalidInput(
            "The {what} {day} is before {patient_code} was born ({birth_year_month}); check "
            "the date.",
            what=what, day=day.isoformat(), patient_code=patient.code, birth_year_month=patient.birth_year_month
        )


# -- therapy sessions -----------------------------------------------------------------------


def create_session(
    db: Database,
    child_code: str,
    therapist_code: str | None,
    session_date: dt.date | str,
    activity: str = "",
    notes: str = "",
) -> TherapySession:
    """A therapy session of a child (with a therapist, if known) on a date."""
    day = v.past_date(session_date, "session date")
    activity = v.text(activity, "activity", ACTIVITY_MAX)
    notes = v.text(notes, "notes", NOTES_MAX)
    with db.session() as s:
        child = records.get_patient(s, str(child_code).strip())
        if child.role is not Role.CHILD:
            raise InvalidInput("{child_code} is registered as a {role_value}, not a child.",
                               child_code=child.code, role_value=child.role.value)
        if child.archived:
            raise InvalidInput("{child_code} is archived; restore the record before adding "
                               "sessions.", child_code=child.code)
        _not_before_birth(child, day, "session date")
        therapist_id = None
        if therapist_code:
            therapist = records.get_patient(s, str(therapist_code).strip())
            if therapist.role is not Role.THERAPIST:
                raise InvalidInput(
                    "{therapist_code} is registered as a {role_value}, not a therapist.",
                    therapist_code=therapist.code, role_value=therapist.role.value
                )
            therapist_id = therapist.id
        session = records.insert_session(
            s, child_id=child.id, therapist_id=therapist_id, session_date=day,
            activity=activity, notes=notes,
        )
        audit.record(s, entity="session", entity_id=session.id, action="create",
                     patient_code=child.code, after=session)
        return session


def list_sessions(db: Database, child_code: str | None = None, *,
                  include_archived: bool = False) -> list[TherapySession]:
    """Sessions by date; only one child's where `child_code` is given. Archived children's
    sessions only when asked: an archived child named here is refused with a sentence
    (services.archived) unless `include_archived`."""
    from clinic_app.services.archived import refuse_archived

    with db.session(write=False) as s:
        child_id = None
        if child_code:
            child = records.get_patient(s, str(child_code).strip())
            refuse_archived(child, include_archived, "session lists")
            child_id = child.id
        return records.list_sessions(s, child_id,
                                     include_archived=include_archived or child_id is not None)


def get_session(db: Database, session_id: int) -> TherapySession:
    with db.session(write=False) as s:
        return records.get_session(s, int(session_id))


def audit_log(db: Database, patient_code: str | None = None) -> list[AuditEntry]:
    """Every change to patient data, oldest first (one patient's where a code is given)."""
    with db.session(write=False) as s:
        return audit.entries(s, patient_code)
