"""Every sentence the core says to the user has its European Portuguese, with the same fields.

The core raises its errors and sends its progress as English templates with fields
(domain.sentence.Sentence); the window translates them through the one catalogue
(clinic_app.language). clinic_app.language.sentences walks the source (AST) and finds every
template passed to a ClinicError subclass, to TaskContext.progress and to Sentence; these tests
fail where one has no Portuguese, where the Portuguese fills other fields, where a call passes
other fields than its template names, and where a sentence is not a template at all (an
f-string, which no catalogue can translate). `python -m clinic_app.language.sentences` prints
the counts.
"""

from __future__ import annotations

import pickle
import textwrap

import pytest

from clinic_app import language
from clinic_app.domain.errors import ClinicError, InvalidInput, NotFound, RecordingError
from clinic_app.domain.sentence import Sentence
from clinic_app.domain.task import TaskContext
from clinic_app.language import sentences


def test_every_core_sentence_has_its_portuguese_with_the_same_fields():
    found, _ = sentences.collect()
    pt = language.catalogue("pt")
    assert len({f.template for f in found}) > 400  # the walk sees the whole core
    missing = sorted({f"{f.where}: {f.template}" for f in found if f.template not in pt})
    assert not missing, "no Portuguese for:\n" + "\n".join(missing)
    other = sorted({f"{f.where}: {f.template!r} -> {pt[f.template]!r}" for f in found
                    if sentences.fields_of(pt[f.template]) != sentences.fields_of(f.template)})
    assert not other, "other fields in Portuguese:\n" + "\n".join(other)


def test_every_core_sentence_is_a_template_and_passes_its_fields():
    found, not_templates = sentences.collect()
    assert not not_templates, "sentences no catalogue can translate:\n" + "\n".join(not_templates)
    wrong = [f"{f.where}: {f.template!r} given {sorted(f.passed)}" for f in found
             if f.passed is not None and f.passed != sentences.fields_of(f.template)]
    assert not wrong, "\n".join(wrong)


def test_the_walk_finds_a_new_untranslated_sentence_and_an_f_string(tmp_path, monkeypatch):
    """The check can fail: a module with a new template and an f-string sentence is caught."""
    (tmp_path / "services").mkdir()
    (tmp_path / "services" / "new.py").write_text(textwrap.dedent('''
        from clinic_app.domain.errors import NotFound

        class Gone(NotFound):
            pass

        def f(code, task):
            task.progress(0.5, "Counting the {what}", what=code)
            if code:
                raise Gone("Nobody has the code {code}.", code=code, details="x")
            raise NotFound(f"No {code}.")
        '''))
    monkeypatch.setattr(sentences, "PACKAGE", tmp_path)
    found, not_templates = sentences.collect()
    assert {f.template for f in found} == {"Counting the {what}", "Nobody has the code {code}."}
    assert all(f.template not in language.catalogue("pt") for f in found)
    assert [n.split(": ", 1)[1] for n in not_templates] == ["f'No {code}.'"]


def test_an_error_keeps_its_template_and_the_command_line_its_english():
    exc = RecordingError("The recording {p} is empty (0 bytes).", p="/videos/a.mp4")
    assert exc.user_message == str(exc) == "The recording /videos/a.mp4 is empty (0 bytes)."
    assert exc.template == "The recording {p} is empty (0 bytes)."
    assert exc.fields == {"p": "/videos/a.mp4"} and exc.exit_code == 2
    assert language.translate("pt", exc.template, **exc.fields) == \
        "A gravação /videos/a.mp4 está vazia (0 bytes)."
    assert language.translate("en", exc.template, **exc.fields) == exc.user_message
    plain = ClinicError("Nothing to correct: give a new height, a new date, or both.")
    assert plain.template == plain.user_message and plain.fields == {}


def test_portuguese_fills_numbers_quotes_words_and_nested_sentences():
    # a decimal comma; a quoted name in «»; a word the core passes as a field; a nested sentence
    exc = InvalidInput("A height of {h:g} m is outside the accepted {min_height_m:.2f}-"
                       "{max_height_m:.2f} m{hint}; {advice}.", h=112.5, min_height_m=0.5,
                       max_height_m=2.3, hint=" (it looks like centimetres: divide by 100)",
                       advice="give the standing height in metres, e.g. 1.12")
    assert language.translate("pt", exc.template, **exc.fields) == (
        "Uma altura de 112,5 m está fora do intervalo aceite de 0,50 a 2,30 m (parece estar "
        "em centímetros: divida por 100); indique a altura de pé em metros, por exemplo, 1,12.")
    assert language.translate("pt", NotFound("A camera named {camera_name!r} already exists.",
                                             camera_name="Sala 2").user_message) == \
        "Já existe uma câmara chamada «Sala 2»."
    progress = Sentence("Recording {number} of {count}: {message}", number=1, count=2,
                        message=Sentence("Frame {frame} of {total}", frame=5, total=100))
    assert progress == "Recording 1 of 2: Frame 5 of 100"
    assert language.translate("pt", progress) == "Gravação 1 de 2: Imagem 5 de 100"


def test_a_sentence_crosses_the_processing_pipe_whole():
    from clinic_app.services.process_runner import _error_payload, _rebuild

    exc = NotFound("There is no recording {recording_id}.", recording_id=7)
    again = _rebuild(pickle.loads(pickle.dumps(_error_payload(exc))))
    assert type(again) is NotFound and again.template == exc.template
    assert again.fields == {"recording_id": 7} and again.user_message == exc.user_message
    said = pickle.loads(pickle.dumps(Sentence("Frame {frame} of {total}", frame=3, total=9)))
    assert isinstance(said, Sentence) and said.fields == {"frame": 3, "total": 9}


def test_progress_sends_its_template_with_the_english():
    seen = []
    task = TaskContext(on_progress=lambda f, m: seen.append(m))
    task.progress(0.5, "Frame {frame} of {total}", frame=5, total=10)
    task.progress(1.0, "Drawing the PDF")
    assert seen == ["Frame 5 of 10", "Drawing the PDF"] and task.message == "Drawing the PDF"
    assert [s.template for s in seen] == ["Frame {frame} of {total}", "Drawing the PDF"]
    assert [language.translate("pt", s) for s in seen] == ["Imagem 5 de 10", "A desenhar o PDF"]


@pytest.mark.parametrize("word", ["Child", "Therapist", "Someone else", "Not a person",
                                  "Not decided", "{role} (person {track})"])
def test_the_video_words_are_in_the_catalogue(word):
    assert word in language.catalogue("pt")


def test_a_reason_kept_as_text_in_the_database_is_read_back_and_translated():
    """A person's role reason is stored as its English text; the window reads it back into
    its template and fields (nested too) and shows the Portuguese (who_controller)."""
    from clinic_app.gui import i18n

    stored = str(Sentence(
        "the adult beside the child: same posture in {agreement:.0%} of shared frames, feet in "
        "view {in_view:.0%}, {posture}", agreement=0.8, in_view=0.95,
        posture=Sentence("{posture} {share:.0%} of the time", posture="standing", share=0.9)))
    assert language.parse(stored)[0].startswith("the adult beside the child")
    i18n.set_language("pt")
    try:
        assert i18n.core_message(stored) == ("o adulto junto da criança: mesma postura em 80% "
                                             "das imagens partilhadas, pés visíveis 95%, de pé "
                                             "90% do tempo")
        assert i18n.core_message("heights tried both ways on 40 frames: cost 0.12 m against "
                                 "0.56 m") == ("alturas experimentadas nos dois sentidos em 40 "
                                               "imagens: custo de 0,12 m contra 0,56 m")
        assert i18n.core_message("an English text the core never said") == ""
    finally:
        i18n.set_language("en")
    assert i18n.core_message(stored) == stored


def test_a_list_of_sentences_kept_as_text_is_read_back_part_by_part():
    """domain.sentence.joined's "; " list: each part is read back on its own (a part whose
    template ends in a field does not swallow the next), and a template that itself holds
    "; " stays whole."""
    from clinic_app.domain.sentence import joined

    parts = [Sentence("{name} is missing from {folder} (obtain it from {where})",
                      name="a.npy", folder="/m", where=Sentence(
                          "the CRMH authors' repository ({url}, README: the data folder and the "
                          "pretrained model)", url="x")),
             Sentence("{name} cannot be used ({state}): {detail}", name="b.pt",
                      state="wrong checksum", detail=Sentence(
                          "its sha256 {actual}... is not the {expected}... it had when it was "
                          "chosen (replaced or damaged since); choose it again if the new file "
                          "is the right one", actual="0123", expected="4567"))]
    listed = joined(parts)
    assert listed == "; ".join(parts) and joined([]) == ""
    template, fields = language.parse(str(listed))
    assert template == "{first}; {rest}" and fields["first"] == parts[0]
    assert language.translate("pt", str(listed), stored=True) == language.translate("pt", listed)
    assert language.translate("pt", listed) == (
        "a.npy não está em /m (onde o obter: o repositório dos autores do CRMH (x, README: a "
        "pasta data e o modelo pré-treinado)); b.pt não pode ser usado (soma de verificação "
        "errada): o seu sha256 0123... não é o 4567... que tinha quando foi escolhido "
        "(substituído ou danificado desde então); escolha-o novamente se o novo ficheiro "
        "estiver correto")
    assert language.parse(str(parts[1].fields["detail"]))[0].startswith("its sha256")


def test_a_field_that_ends_its_own_sentence_takes_the_templates_full_stop():
    # "{reason}." with a reason that is a sentence: one full stop, in English and in Portuguese
    reason = Sentence("{name} cannot be used ({what})", name="a.npy", what="missing") + "."
    refused = InvalidInput("{location} cannot be used as {name}: {module}.",
                           location="/x/a.npy", name="J.npy", module=reason)
    assert str(refused) == "/x/a.npy cannot be used as J.npy: a.npy cannot be used (missing)."
    assert language.translate("pt", refused.template, **refused.fields).endswith(
        "(missing).")
    # a field that does not end a sentence, or one that is quoted, keeps the template's stop
    assert Sentence("Saved to {path}.", path="/tmp/r.pdf") == "Saved to /tmp/r.pdf."
    assert Sentence("No patient {code!r}.", code="C1.") == "No patient 'C1.'."
