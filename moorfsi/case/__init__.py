"""Case files: TOML validated by pydantic models.

``load_case(path)`` returns a :class:`moorfsi.case.models.Case` or raises
:class:`CaseError` whose message names each bad key, its value and what is allowed.
"""

from moorfsi.case.loader import CaseError, load_case, load_case_text  # noqa: F401
