"""Every sentence the Qt-free core says to the user, found in its source: the English templates
raised as errors (domain.errors.ClinicError and its subclasses), sent as progress
(domain.task.TaskContext.progress) and made as domain.sentence.Sentence.

The catalogue test (tests/test_core_sentences.py) checks that each has its Portuguese with the
same fields; `python -m clinic_app.language.sentences` prints how many there are and how many
the catalogue translates. The command line (cli/) and the benchmarks speak English only and are
not searched; the window's own texts go through gui.i18n.tr and are checked by its own test.
"""

from __future__ import annotations

import ast
import string
from dataclasses import dataclass
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1]
#: English-only parts: the command line's and the benchmarks' sentences are never in a window
ENGLISH_ONLY = ("cli", "benchmarks")


@dataclass(frozen=True)
class Found:
    """One sentence at one place: its template, the fields the call passes (None: not known
    statically, e.g. a `**fields` pass-through), where it is."""

    template: str
    passed: frozenset[str] | None
    where: str


def fields_of(template: str) -> set[str]:
    """The `{field}` names a template fills."""
    return {name.split(".")[0].split("[")[0] for _, name, _, _ in string.Formatter().parse(template)
            if name}


def _modules() -> dict[str, ast.Module]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE)
        if rel.parts[0] in ENGLISH_ONLY:
            continue
        out[str(rel)] = ast.parse(path.read_text(encoding="utf-8"))
    return out


def _error_classes(modules: dict[str, ast.Module]) -> set[str]:
    """ClinicError, its subclasses in domain.errors and every class that derives from one of
    them, by name, anywhere in the package."""
    from clinic_app.domain import errors

    names = {name for name, obj in vars(errors).items()
             if isinstance(obj, type) and issubclass(obj, errors.ClinicError)}
    classes = [node for tree in modules.values() for node in ast.walk(tree)
               if isinstance(node, ast.ClassDef)]
    grew = True
    while grew:
        grew = False
        for node in classes:
            bases = {b.id if isinstance(b, ast.Name) else getattr(b, "attr", "") for b in node.bases}
            if node.name not in names and bases & names:
                names.add(node.name)
                grew = True
    return names


def _constants(modules: dict[str, ast.Module]) -> dict[str, str]:
    """Module-level NAME = "text" constants (a template kept in a constant)."""
    out: dict[str, str] = {}
    for tree in modules.values():
        for node in tree.body:
            if (isinstance(node, ast.Assign) and len(node.targets) == 1
                    and isinstance(node.targets[0], ast.Name)
                    and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str)):
                out[node.targets[0].id] = node.value.value
    return out


def _template_arg(node: ast.Call, errors: set[str]) -> ast.expr | None:
    func = node.func
    if isinstance(func, ast.Name) and (func.id in errors or func.id == "Sentence"):
        return node.args[0] if node.args else None
    if isinstance(func, ast.Attribute) and func.attr == "progress" and len(node.args) >= 2:
        return node.args[1]
    if isinstance(func, ast.Name) and func.id == "_flush_unique" and len(node.args) >= 2:
        return node.args[1]
    return None


def _passed(node: ast.Call) -> frozenset[str] | None:
    if any(k.arg is None for k in node.keywords):
        return None
    return frozenset(k.arg for k in node.keywords if k.arg not in (None, "details"))


def collect() -> tuple[list[Found], list[str]]:
    """(every template found, the places whose sentence is not a template the source states:
    an f-string or a text built elsewhere, which no catalogue can translate)."""
    modules = _modules()
    errors = _error_classes(modules)
    constants = _constants(modules)
    found: list[Found] = []
    unknown: list[str] = []
    for rel, tree in modules.items():
        passing = {a.arg for f in ast.walk(tree) if isinstance(f, ast.FunctionDef | ast.AsyncFunctionDef)
                   for a in (*f.args.posonlyargs, *f.args.args, *f.args.kwonlyargs)}
        for node in ast.walk(tree):
            if not isinstance(node, ast.Call):
                continue
            arg = _template_arg(node, errors)
            if arg is None:
                continue
            where = f"{rel}:{node.lineno}"
            if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                if arg.value:
                    found.append(Found(arg.value, _passed(node), where))
            elif isinstance(arg, ast.Name) and arg.id in constants:
                found.append(Found(constants[arg.id], _passed(node), where))
            elif _is_passed_through(arg, passing):
                continue
            else:
                unknown.append(f"{where}: {ast.unparse(arg)[:80]}")
    return found, unknown


def _is_passed_through(arg: ast.expr, parameters: set[str]) -> bool:
    """A sentence made elsewhere and handed on whole: a window text already translated
    (`tr(...)`), another error's template (`exc.template` with its `**exc.fields`), a
    message parameter forwarded (a progress relay, a helper's template)."""
    if isinstance(arg, ast.Call) and isinstance(arg.func, ast.Name) and arg.func.id == "tr":
        return True
    if isinstance(arg, ast.Attribute) and arg.attr in ("template", "message"):
        return True
    return isinstance(arg, ast.Name) and (arg.id in parameters or arg.id == "template")


def templates() -> dict[str, set[str]]:
    """Each distinct template and the fields it fills."""
    found, _ = collect()
    return {f.template: fields_of(f.template) for f in found}


def main() -> None:
    from clinic_app.language import catalogue

    found, unknown = collect()
    distinct = templates()
    pt = catalogue("pt")
    translated = [t for t, fields in distinct.items()
                  if t in pt and fields_of(pt[t]) == fields]
    print(f"core sentences: {len(found)} places, {len(distinct)} distinct templates")
    print(f"translated into Portuguese (same fields): {len(translated)} of {len(distinct)}")
    print(f"sentences that are not a template (cannot be translated): {len(unknown)}")
    for line in unknown:
        print("  " + line)


if __name__ == "__main__":
    main()
