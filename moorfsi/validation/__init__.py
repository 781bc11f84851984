"""Validation cases of the thesis, each runnable as ``moorfsi validate NAME``.

Every module in this package that defines cases registers them with
:func:`moorfsi.validation.registry.validation_case`; the registry discovers the modules
itself, so adding a case means adding one file.
"""

from moorfsi.validation.registry import (  # noqa: F401
    Metric,
    ValidationContext,
    available_cases,
    run_validation,
    validation_case,
)
