"""Read a TOML case file into the validated :class:`~moorfsi.case.models.Case`."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pydantic


class CaseError(ValueError):
    """A case file that cannot be used; the message says which key, which value and why."""


#: what a strict field wanted, by pydantic error type
_WANTED = {"float_type": "must be a number (an integer or a float)",
           "int_type": "must be an integer", "bool_type": "must be true or false",
           "string_type": "must be a string (in quotes)", "list_type": "must be a list [ ... ]",
           "model_type": "must be a table", "dict_type": "must be a table"}
#: TOML's names of the Python types tomllib gives
_TOML_TYPES = {bool: "a bool (true/false)", str: "a string", list: "a list", dict: "a table",
               int: "an integer", float: "a float"}


def format_validation_error(error: pydantic.ValidationError) -> str:
    """One line per problem: ``key.path: value ...: message``."""
    lines = []
    for item in error.errors():
        # (a union's member tags, such as "list[...]", are not keys: left out)
        location = ".".join(str(part) for part in item["loc"]
                            if not (isinstance(part, str) and "[" in part)) or "(top level)"
        value = item.get("input")
        shown = repr(value)
        if len(shown) > 80:
            shown = shown[:77] + "..."
        message = item["msg"]
        if message.startswith("Value error, "):
            message = message[len("Value error, "):]
        kind = _TOML_TYPES.get(type(value), type(value).__name__)
        if item["type"] in _WANTED:
            message = f"{_WANTED[item['type']]}, not {kind}"
        if item["type"] == "extra_forbidden":
            message = "unknown key (check its spelling; see the example cases in cases/)"
            lines.append(f"{location}: {message}")
            continue
        if item["type"] == "missing":
            lines.append(f"{location}: required key is missing")
            continue
        lines.append(f"{location} = {shown}: {message}")
    return "\n".join(lines)


def load_case_text(text: str, source: str = "<string>"):
    """Parse and validate case-file text; raise :class:`CaseError` on any problem."""
    from moorfsi.case.models import Case

    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{source}: not valid TOML: {exc}") from None
    return load_case_data(data, source)


def load_case_data(data: dict, source: str = "<data>"):
    """Validate already-parsed case data (a dict as from TOML)."""
    from moorfsi.case.models import Case

    try:
        return Case.model_validate(data)
    except pydantic.ValidationError as exc:
        raise CaseError(f"{source}: invalid case file\n{format_validation_error(exc)}") from None
    except (ValueError, TypeError, OverflowError) as exc:  # defensive: never a traceback
        raise CaseError(f"{source}: invalid case file\n{exc}") from None


def load_case(path: str | Path):
    """Load and validate the case file at ``path``."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseError(f"{path}: no such case file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(f"{path}: cannot read the case file: {exc}") from None
    return load_case_text(text, source=str(path))
